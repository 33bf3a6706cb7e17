/*
 * fe_mesh.c - the structured polar Q9 mesh of fe.h: element boundaries from
 * the layers and segments, the node grid (every element corner, edge
 * midpoint and centre), the nodes that some solid element uses, their exact
 * polar positions, and the connectivity.
 */
#include "fe/fe.h"
#include "base/alloc.h"
#include "base/units.h"

#include <math.h>
#include <string.h>

void fe_mesh_free(fe_mesh *m)
{
  if (!m) return;
  gs_free(m->rb);
  gs_free(m->tb);
  gs_free(m->node);
  gs_free(m->x);
  gs_free(m->y);
  gs_free(m->grow);
  gs_free(m->gcol);
  gs_free(m->conn);
  gs_free(m->ereg);
  gs_free(m->erow);
  gs_free(m->ecol);
  gs_free(m->eat);
  memset(m, 0, sizeof *m);
}

int fe_mesh_node_at(const fe_mesh *m, int grow, int gcol)
{
  if (grow < 0 || grow >= m->gr) return -1;
  if (m->periodic) gcol = ((gcol % m->gc) + m->gc) % m->gc;
  else if (gcol < 0 || gcol >= m->gc) return -1;
  return m->node[grow * m->gc + gcol];
}

/* Radius (angle) of node-grid row (column) g: element boundaries at even g,
 * midpoints at odd g. */
static double grid_value(const double *b, int g)
{
  return g % 2 == 0 ? b[g / 2] : 0.5 * (b[g / 2] + b[g / 2 + 1]);
}

/* Position of boundary d of div elements, 0..1, graded as fe.h says:
 * FE_GRADE_BOTH the Chebyshev points (1 - cos(pi d/div))/2; FE_GRADE_LOW
 * sizes 1, 2, 4, .. from the low end (boundary (2^d - 1)/(2^div - 1));
 * FE_GRADE_HIGH the mirror image. */
static double spacing(int d, int div, int grade)
{
  if (grade == FE_GRADE_BOTH && div >= 3) return 0.5 * (1.0 - cos(GS_PI * (double)d / (double)div));
  if (grade == FE_GRADE_LOW && div >= 2) return (ldexp(1.0, d) - 1.0) / (ldexp(1.0, div) - 1.0);
  if (grade == FE_GRADE_HIGH && div >= 2)
    return 1.0 - (ldexp(1.0, div - d) - 1.0) / (ldexp(1.0, div) - 1.0);
  return (double)d / (double)div;
}

static gs_status spec_check(const fe_grid_spec *s, gs_error *err)
{
  if (s->nlayer < 1 || s->nseg < 1 || !s->r || !s->t || !s->rdiv || !s->tdiv || !s->region)
    return GS_FAIL(err, GS_EINPUT, "fe: empty mesh spec (%d layers, %d segments)", s->nlayer,
                   s->nseg);
  for (int l = 0; l < s->nlayer; l++)
    if (!(s->r[l + 1] > s->r[l]) || s->rdiv[l] < 1 || !(s->r[l] > 0.0))
      return GS_FAIL(err, GS_EINPUT, "fe: layer %d: r %g..%g m with %d elements", l, s->r[l],
                     s->r[l + 1], s->rdiv[l]);
  for (int k = 0; k < s->nseg; k++)
    if (!(s->t[k + 1] > s->t[k]) || s->tdiv[k] < 1)
      return GS_FAIL(err, GS_EINPUT, "fe: segment %d: theta %g..%g rad with %d elements", k,
                     s->t[k], s->t[k + 1], s->tdiv[k]);
  if (s->periodic && fabs(s->t[s->nseg] - s->t[0] - 2.0 * GS_PI) > 1e-9)
    return GS_FAIL(err, GS_EINPUT, "fe: a periodic mesh spans %g rad, not 2 pi",
                   s->t[s->nseg] - s->t[0]);
  return GS_OK;
}

gs_status fe_mesh_build(const fe_grid_spec *s, fe_mesh *m, gs_error *err)
{
  memset(m, 0, sizeof *m);
  gs_status st = spec_check(s, err);
  if (st != GS_OK) return st;
  int nrow = 0, ncol = 0;
  for (int l = 0; l < s->nlayer; l++) nrow += s->rdiv[l];
  for (int k = 0; k < s->nseg; k++) ncol += s->tdiv[k];
  m->nrow = nrow;
  m->ncol = ncol;
  m->periodic = s->periodic;
  m->gr = 2 * nrow + 1;
  m->gc = s->periodic ? 2 * ncol : 2 * ncol + 1;
  const size_t ng = (size_t)m->gr * (size_t)m->gc;
  const size_t ne = (size_t)nrow * (size_t)ncol;
  m->rb = gs_malloc((size_t)(nrow + 1) * sizeof *m->rb);
  m->tb = gs_malloc((size_t)(ncol + 1) * sizeof *m->tb);
  m->node = gs_malloc(ng * sizeof *m->node);
  unsigned char *reg = gs_malloc(ne);
  if (!m->rb || !m->tb || !m->node || !reg) {
    gs_free(reg);
    fe_mesh_free(m);
    return GS_FAIL(err, GS_ENOMEM, "fe: out of memory for a %d x %d mesh", nrow, ncol);
  }
  int i = 0;
  for (int l = 0; l < s->nlayer; l++)
    for (int d = 0; d < s->rdiv[l]; d++, i++)
      m->rb[i] = s->r[l] + (s->r[l + 1] - s->r[l]) * spacing(d, s->rdiv[l], s->rgrade ? s->rgrade[l] : FE_GRADE_UNIFORM);
  m->rb[nrow] = s->r[s->nlayer];
  int j = 0;
  for (int k = 0; k < s->nseg; k++)
    for (int d = 0; d < s->tdiv[k]; d++, j++)
      m->tb[j] = s->t[k] + (s->t[k + 1] - s->t[k]) * spacing(d, s->tdiv[k], s->tgrade ? s->tgrade[k] : FE_GRADE_UNIFORM);
  m->tb[ncol] = s->t[s->nseg];

  /* regions of the elements, row by row */
  int row = 0;
  for (int l = 0; l < s->nlayer; l++)
    for (int d = 0; d < s->rdiv[l]; d++, row++) {
      int col = 0;
      for (int k = 0; k < s->nseg; k++)
        for (int e = 0; e < s->tdiv[k]; e++, col++)
          reg[(size_t)row * (size_t)ncol + (size_t)col] = s->region[l * s->nseg + k];
    }

  /* nodes used by a solid element */
  for (size_t q = 0; q < ng; q++) m->node[q] = -1;
  int nelem = 0;
  for (int r = 0; r < nrow; r++)
    for (int c = 0; c < ncol; c++) {
      if (reg[(size_t)r * (size_t)ncol + (size_t)c] == FE_VOID) continue;
      nelem++;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
          int gc = 2 * c + b;
          if (m->periodic) gc %= m->gc;
          m->node[(2 * r + a) * m->gc + gc] = 0;
        }
    }
  int nnode = 0;
  for (size_t q = 0; q < ng; q++)
    if (m->node[q] == 0) m->node[q] = nnode++;
    else m->node[q] = -1;
  m->nnode = nnode;
  m->nelem = nelem;
  m->x = gs_malloc((size_t)nnode * sizeof *m->x);
  m->y = gs_malloc((size_t)nnode * sizeof *m->y);
  m->grow = gs_malloc((size_t)nnode * sizeof *m->grow);
  m->gcol = gs_malloc((size_t)nnode * sizeof *m->gcol);
  m->conn = gs_malloc((size_t)nelem * 9 * sizeof *m->conn);
  m->ereg = gs_malloc((size_t)nelem);
  m->erow = gs_malloc((size_t)nelem * sizeof *m->erow);
  m->ecol = gs_malloc((size_t)nelem * sizeof *m->ecol);
  m->eat = gs_malloc(ne * sizeof *m->eat);
  if (!m->x || !m->y || !m->grow || !m->gcol || !m->conn || !m->ereg || !m->erow || !m->ecol || !m->eat ||
      nelem == 0) {
    gs_free(reg);
    fe_mesh_free(m);
    if (nelem == 0) return GS_FAIL(err, GS_EINPUT, "fe: the mesh has no solid element");
    return GS_FAIL(err, GS_ENOMEM, "fe: out of memory for %d nodes", nnode);
  }
  for (int gr = 0; gr < m->gr; gr++)
    for (int gc = 0; gc < m->gc; gc++) {
      const int q = m->node[gr * m->gc + gc];
      if (q < 0) continue;
      const double r = grid_value(m->rb, gr), t = grid_value(m->tb, gc);
      m->x[q] = r * cos(t);
      m->y[q] = r * sin(t);
      m->grow[q] = gr;
      m->gcol[q] = gc;
    }
  int e = 0;
  for (int r = 0; r < nrow; r++)
    for (int c = 0; c < ncol; c++) {
      const unsigned char g = reg[(size_t)r * (size_t)ncol + (size_t)c];
      m->eat[(size_t)r * (size_t)ncol + (size_t)c] = g == FE_VOID ? -1 : e;
      if (g == FE_VOID) continue;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) m->conn[9 * e + 3 * a + b] = fe_mesh_node_at(m, 2 * r + a, 2 * c + b);
      m->ereg[e] = g;
      m->erow[e] = r;
      m->ecol[e] = c;
      e++;
    }
  gs_free(reg);
  return GS_OK;
}
