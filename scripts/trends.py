#!/usr/bin/env python3
"""The seed's trends T1-T9 (shared/MODEL.md section 15) for each model form.

Usage: scripts/trends.py [--jobs J] [--out DIR] [--forms F1,F2,..] [--score-only]

A form is RING:COUPLING, RING in modal | quasi_static, COUPLING in beam |
radial | seed | fe (default: all eight).  For each form it runs, with
`gesopt sweep` at the default settings (configs/default.yaml: n = 24,
H = 0.4 mm, H' = 1.2 mm, alpha = 2.5 deg, 10,000 r/min, 1,000 N unless
varied; one run per point), the GES sweeps that MODEL.md section 15
measures, and the rigid-support points once (the rigid support has no
ring flexure and no beams: it is the same for every form).  It then
scores every trend exactly as section 15 states it, writes DIR/trends.json
and DIR/table.md (the table of docs/validation.md section 2.4), and prints
the table.  A run that fails or is not steady counts its trend as not
reproduced.  Nothing is tuned: the forms run with the same constants.

The rule that picks the project's default form (docs/validation.md section
2.5): the default form must reproduce the seed's headline, each part beyond
the scatter of a difference of two levels (sqrt(2) x SCATTER_DB): T5 (BES
below BRS at 1000, 1400 and 2000 N) and BES below BRS at 10k, 12k and 14k
r/min at 1000 N.  Among the forms that do, a form whose support matches its
finite elements (the fe forms) comes before one that does not; then the one
that reproduces the most of T1-T9; on a tie, the cheaper one (the wall time
of its sweeps).

A point whose slot does not fit its transition zone (the post constraint:
the fe forms refuse it, e.g. alpha = 1 deg at H' = 1.2 mm) is left out of
its sweep for that form, and the table says which.  The script prints the rule's table (a `headline` column), the
form it picks and whether that is the form `gesopt config` resolves by
default; it exits 1 when they disagree (or no form passes the headline).

Environment: GESOPT (binary, default ./build/gesopt), RESUME=1 keeps the
sweep folders (their stores serve what they hold).
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import time

CFG = "configs/default.yaml"
SCORE_ONLY = False
# the scatter of one level, dB (docs/validation.md section 1.2): a trend
# decided by less than this is reported as within the scatter
SCATTER_DB = 0.3
COUPLINGS = ("beam", "radial", "seed", "fe")
FORMS = [(r, c) for r in ("modal", "quasi_static") for c in COUPLINGS]
# the couplings whose support is its finite elements (ges.c ges_couplings[].reduced)
FE_COUPLINGS = ("fe",)
GES_SWEEPS = {
    "n": ["--vary", "ges.arc_count=16:32:2"],
    "H": ["--vary", "ges.beam_thickness_mm=0.2,0.3,0.4,0.5,0.6,0.8"],
    "Hp": ["--vary", "ges.groove_gap_mm=0.4:1.6:0.4"],
    "alpha": ["--vary", "ges.transition_angle_deg=1,2,2.5,3,4,5"],
    "Fr": ["--vary", "operating.radial_load_N=800,1000,1400,2000"],
    "low": ["--vary", "ges.arc_count=16,20", "--set", "operating.radial_load_N=400"],
    "speed": ["--vary", "operating.speed_rpm=4000,6000,10000,12000,14000"],
}
RIGID_SWEEPS = {
    "Fr": ["--vary", "operating.radial_load_N=400,800,1000,1400,2000"],
    "speed": ["--vary", "operating.speed_rpm=4000,6000,10000,12000,14000"],
}


def sweep(g, out, args, support, sets, jobs):
    """Run one sweep into out unless its sweep.csv is there (RESUME=1)."""
    csvp = os.path.join(out, "sweep.csv")
    if (SCORE_ONLY or os.environ.get("RESUME") == "1") and os.path.exists(csvp):
        return csvp
    if SCORE_ONLY:
        raise SystemExit(f"trends: --score-only: {csvp} is missing")
    if os.path.exists(out):
        shutil.rmtree(out)
    cmd = [g, "sweep", CFG] + args + ["--support", support, "--out", out, "--jobs", str(jobs)]
    for s in sets:
        cmd += ["--set", s]
    print("+", " ".join(cmd), file=sys.stderr, flush=True)
    t0 = time.time()
    rc = subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode
    if rc not in (0, 1):  # 1: some run not steady; it is scored as such
        raise SystemExit(f"trends: {' '.join(cmd)} exited {rc}")
    with open(os.path.join(out, "wall_s.txt"), "w") as f:
        f.write(f"{time.time() - t0:.1f}\n")
    return csvp


def refused(r):
    """A point the post constraint refuses (the slot does not fit: fe forms)."""
    return r["steady"] != "1" and "the post constraint" in r.get("reason", "")


def rows(csvp, key=None, skipped=None):
    """{value of key (float) or None: row} of the sweep's GES or rigid rows; points the
    post constraint refuses are left out (and their values appended to skipped)."""
    out = {}
    with open(csvp) as f:
        for r in csv.DictReader(f):
            if refused(r):
                if skipped is not None:
                    skipped.append(float(r[key]) if key else None)
                continue
            ok = r["valid"] == "1" and r["steady"] == "1"
            d = {
                "ok": ok,
                "L": float(r["level_dB"]) if ok else None,
                "a": float(r["a_rms_m_s2"]) if ok else None,
                "slip": float(r["cage_slip"]) if ok else None,
                "fvc": float(r["f_vc_Hz"]) if ok else None,
                "support": r["support"],
                "reason": r.get("reason", ""),
            }
            out[(float(r[key]) if key else None, r["support"])] = d
    return out


def series(csvp, key, skipped=None):
    return {k[0]: v for k, v in rows(csvp, key, skipped).items() if k[1] == "ges"}


def rng(s):
    v = [x["L"] for x in s.values()]
    return max(v) - min(v)


def allok(*ss):
    return all(x["ok"] for s in ss for x in s.values())


def fmt(x, d=2):
    return "-" if x is None else f"{x:.{d}f}"


def score(ges, rig):
    """The nine trends: {T: (reproduced, figures in words)}."""
    T = {}
    n, H, Hp, al = ges["n"], ges["H"], ges["Hp"], ges["alpha"]
    # T1: argmin over n = 16:32:2 at n = 22, 24 or 26
    if allok(n):
        nmin = min(n, key=lambda k: n[k]["L"])
        good = [k for k in n if k in (22, 24, 26)]
        bad = [k for k in n if k not in (22, 24, 26)]
        mg = (min(n[k]["L"] for k in bad) - n[nmin]["L"] if nmin in good
              else n[nmin]["L"] - min(n[k]["L"] for k in good))
        T["T1"] = (nmin in (22, 24, 26), f"min at n = {nmin:.0f} ({n[nmin]['L']:.2f} dB)", mg)
    else:
        T["T1"] = (False, "a run failed or was not steady", None)
    # T2: argmin over H at 0.3-0.5 mm
    if allok(H):
        hmin = min(H, key=lambda k: H[k]["L"])
        ing = lambda k: 0.3 - 1e-9 <= k <= 0.5 + 1e-9
        mg = (min(H[k]["L"] for k in H if not ing(k)) - H[hmin]["L"] if ing(hmin)
              else H[hmin]["L"] - min(H[k]["L"] for k in H if ing(k)))
        T["T2"] = (ing(hmin), f"min at H = {hmin:g} mm ({H[hmin]['L']:.2f} dB)", mg)
    else:
        T["T2"] = (False, "a run failed or was not steady", None)
    if allok(n, H, Hp, al):
        rn, rh, rp, ra = rng(n), rng(H), rng(Hp), rng(al)
        T["T3"] = (rp < ra < rh, f"ranges H' {rp:.2f} < alpha {ra:.2f} < H {rh:.2f} dB?",
                   min(ra - rp, rh - ra))
        T["T4"] = (rn > max(rh, rp, ra), f"range n {rn:.2f} dB against max {max(rh, rp, ra):.2f}",
                   rn - max(rh, rp, ra))
    else:
        T["T3"] = T["T4"] = (False, "a run failed or was not steady", None)
    fr, rfr = ges["Fr"], rig["Fr"]
    ref = fr.get(1000.0)

    def red_db(g, r):
        return r["L"] - g["L"]

    if allok(fr) and all(rfr[l]["ok"] for l in (800.0, 1000.0, 1400.0, 2000.0)):
        d = {l: red_db(fr[l], rfr[l]) for l in (800.0, 1000.0, 1400.0, 2000.0)}
        T["T5"] = (all(d[l] > 0 for l in (1000.0, 1400.0, 2000.0)),
                   "BRS - BES = " + ", ".join(f"{d[l]:+.2f}" for l in (1000.0, 1400.0, 2000.0))
                   + " dB at 1000, 1400, 2000 N", min(d[l] for l in (1000.0, 1400.0, 2000.0)))
        pct = {l: 100.0 * (rfr[l]["a"] - fr[l]["a"]) / rfr[l]["a"] for l in d}
        lmax = max(pct, key=lambda l: pct[l])
        T["T6"] = (lmax == 1400.0 and pct[lmax] > 0,
                   f"largest reduction {pct[lmax]:+.1f} % at {lmax:.0f} N (a_rms; 800..2000 N: "
                   + ", ".join(f"{pct[l]:+.1f}" for l in sorted(pct)) + ")",
                   min(d[1400.0], d[1400.0] - max(d[l] for l in d if l != 1400.0)))
    else:
        T["T5"] = T["T6"] = (False, "a run failed or was not steady", None)
    lo, r400 = ges["low"], rig["Fr"].get(400.0)
    if allok(lo) and r400 and r400["ok"]:
        d = {k: lo[k]["L"] - r400["L"] for k in (16.0, 20.0)}
        T["T7"] = (all(d[k] > 0 for k in d),
                   f"BES - BRS at 400 N: n = 16 {d[16.0]:+.2f}, n = 20 {d[20.0]:+.2f} dB",
                   min(d.values()))
    else:
        T["T7"] = (False, "a run failed or was not steady", None)
    sp, rsp = ges["speed"], rig["speed"]
    if allok(sp, rsp):
        d = {s: rsp[s]["L"] - sp[s]["L"] for s in sp}
        hi = [d[s] for s in (10000.0, 12000.0, 14000.0)]
        lo_abs = sum(abs(d[s]) for s in (4000.0, 6000.0)) / 2.0
        mhi = sum(hi) / 3.0
        T["T8"] = (all(x > 0 for x in hi) and lo_abs < mhi,
                   "BRS - BES = " + ", ".join(f"{x:+.2f}" for x in hi)
                   + f" dB at 10k, 12k, 14k r/min; mean |BES - BRS| at 4k, 6k {lo_abs:.2f} dB"
                   + f" against mean reduction {mhi:.2f} dB", min(min(hi), mhi - lo_abs))
    else:
        T["T8"] = (False, "a run failed or was not steady", None)
    rref = rfr.get(1000.0)
    if ref and ref["ok"] and rref and rref["ok"]:
        T["T9"] = (ref["fvc"] > rref["fvc"] and ref["slip"] < rref["slip"],
                   f"f_vc {ref['fvc']:.1f} against {rref['fvc']:.1f} Hz, slip "
                   f"{100 * ref['slip']:.3f} against {100 * rref['slip']:.3f} %", None)
    else:
        T["T9"] = (False, "a run failed or was not steady", None)
    return T


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="results/trends")
    ap.add_argument("--forms", default=",".join(f"{r}:{c}" for r, c in FORMS))
    ap.add_argument("--score-only", action="store_true")
    a = ap.parse_args()
    g = os.environ.get("GESOPT", "./build/gesopt")
    forms = [tuple(f.split(":")) for f in a.forms.split(",")]
    global SCORE_ONLY
    SCORE_ONLY = a.score_only
    os.makedirs(a.out, exist_ok=True)
    rig = {}
    for name, args in RIGID_SWEEPS.items():
        key = "operating.radial_load_N" if name == "Fr" else "operating.speed_rpm"
        p = sweep(g, os.path.join(a.out, "rigid", name), args, "rigid", [], a.jobs)
        rig[name] = {k[0]: v for k, v in rows(p, key).items()}
    keys = {"n": "ges.arc_count", "H": "ges.beam_thickness_mm", "Hp": "ges.groove_gap_mm",
            "alpha": "ges.transition_angle_deg", "Fr": "operating.radial_load_N",
            "low": "ges.arc_count", "speed": "operating.speed_rpm"}
    result = {"rigid": {s: {str(k): v for k, v in d.items()} for s, d in rig.items()}, "forms": {}}
    for ring, coup in forms:
        fdir = os.path.join(a.out, f"{ring}-{coup}")
        sets = [f"ring.flexure={ring}", f"ges.coupling={coup}"]
        ges, wall, skipped = {}, 0.0, {}
        for name, args in GES_SWEEPS.items():
            p = sweep(g, os.path.join(fdir, name), args, "ges", sets, a.jobs)
            sk = []
            ges[name] = series(p, keys[name], sk)
            if sk:
                skipped[name] = sk
            w = os.path.join(fdir, name, "wall_s.txt")
            if os.path.exists(w):
                wall += float(open(w).read())
        T = score(ges, rig)
        result["forms"][f"{ring}:{coup}"] = {
            "reproduced": sum(1 for v in T.values() if v[0]),
            "trends": {k: {"reproduced": v[0], "figures": v[1], "margin_dB": v[2]}
                       for k, v in T.items()},
            "reproduced_beyond_scatter": sum(1 for v in T.values()
                                             if v[0] and (v[2] is None or abs(v[2]) > SCATTER_DB)),
            "reference_level_dB": ges["Fr"].get(1000.0, {}).get("L"),
            "sweep_wall_s": wall,
            "skipped_by_post_constraint": {s: v for s, v in skipped.items()},
            "series": {s: {str(k): v["L"] for k, v in d.items()} for s, d in ges.items()},
        }
    for ring, coup in forms:
        f = result["forms"][f"{ring}:{coup}"]
        f["headline"], f["headline_words"] = headline(f["series"], result["rigid"])
    rref = rig["Fr"].get(1000.0, {}).get("L")
    lines = ["| trend | " + " | ".join(f"{r} / {c}" for r, c in forms) + " |",
             "|---|" + "---|" * len(forms)]
    for t in [f"T{i}" for i in range(1, 10)]:
        cells = []
        for r, c in forms:
            v = result["forms"][f"{r}:{c}"]["trends"][t]
            mg = v["margin_dB"]
            tag = "" if mg is None else (f" (margin {mg:+.2f} dB" +
                                          (", within the scatter)" if abs(mg) <= SCATTER_DB else ")"))
            cells.append(("**yes**: " if v["reproduced"] else "no: ") + v["figures"] + tag)
        lines.append(f"| {t} | " + " | ".join(cells) + " |")
    lines.append("| reproduced | " + " | ".join(
        f"**{result['forms'][f'{r}:{c}']['reproduced']} / 9**" for r, c in forms) + " |")
    lines.append("| reproduced beyond the scatter | " + " | ".join(
        f"{result['forms'][f'{r}:{c}']['reproduced_beyond_scatter']} / 9" for r, c in forms) + " |")
    lines.append("| level at the reference point (BRS " + fmt(rref) + " dB) | " + " | ".join(
        fmt(result["forms"][f"{r}:{c}"]["reference_level_dB"]) + " dB" for r, c in forms) + " |")
    lines.append("| wall time of its sweeps | " + " | ".join(
        f"{result['forms'][f'{r}:{c}']['sweep_wall_s']:.0f} s" for r, c in forms) + " |")
    lines.append("| points left out (the slot does not fit: post constraint) | " + " | ".join(
        (", ".join(f"{s} = {', '.join(f'{x:g}' for x in v)}"
                   for s, v in result["forms"][f"{r}:{c}"]["skipped_by_post_constraint"].items())
         or "none") for r, c in forms) + " |")
    lines.append("| headline (the rule) | " + " | ".join(
        ("**yes**: " if result["forms"][f"{r}:{c}"]["headline"] else "no: ")
        + result["forms"][f"{r}:{c}"]["headline_words"] for r, c in forms) + " |")
    pick, rule_lines = apply_rule(result["forms"], forms)
    result["rule"] = {"pick": pick, "text": RULE}
    lines += ["", "Rule: " + RULE, "", "| form | headline | support matches its FE | reproduced "
              "| beyond the scatter | wall time of its sweeps | default by the rule |",
              "|---|---|---|---|---|---|---|"]
    lines += rule_lines
    table = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(table)
    with open(os.path.join(a.out, "trends.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(table)
    dflt = project_default(g)
    if pick is None:
        print("trends: no form reproduces the seed's headline beyond the scatter", file=sys.stderr)
        return 1
    agree = dflt == pick
    print(f"rule picks {pick[0]} / {pick[1]}; the project default (gesopt config) is "
          f"{dflt[0]} / {dflt[1]}: " + ("agrees" if agree else "DISAGREES"))
    return 0 if agree else 1


RULE = ("the default form reproduces the seed's headline, T5 and BES below BRS at 10k, 12k and "
        "14k r/min at 1000 N, each beyond the scatter of a difference (sqrt(2) x "
        f"{SCATTER_DB} dB); among those, a form whose support matches its finite elements "
        "(ges.coupling fe) before one that does not; then the most of T1-T9; on a tie, the "
        "cheaper one")


def headline(series, rigid):
    """(passes, words): BRS - BES at 1000, 1400, 2000 N and at 10k, 12k, 14k r/min, each
    beyond sqrt(2) x SCATTER_DB.  series: the form's GES levels by sweep; rigid: by sweep."""
    s2 = 2 ** 0.5 * SCATTER_DB
    parts, ok = [], True
    for sw, pts, unit in (("Fr", (1000.0, 1400.0, 2000.0), "N"),
                          ("speed", (10000.0, 12000.0, 14000.0), "r/min")):
        d = []
        for x in pts:
            g = series.get(sw, {}).get(str(x))
            r = rigid.get(sw, {}).get(str(x), {})
            if g is None or not r.get("ok"):
                ok = False
                d.append(None)
                continue
            d.append(r["L"] - g)
            ok = ok and r["L"] - g > s2
        parts.append(", ".join(fmt(v, 1) if v is not None else "failed" for v in d)
                     + f" dB at {', '.join(f'{x:g}' for x in pts)} {unit}")
    return ok, "BRS - BES " + "; ".join(parts) + f" (beyond {s2:.2f} dB each?)"


def apply_rule(res, forms):
    """The form the rule picks (or None) and the rule table's rows."""
    cand = [(r, c) for r, c in forms if res[f"{r}:{c}"]["headline"]]
    pick = None
    if cand:
        pick = max(cand, key=lambda f: (f[1] in FE_COUPLINGS,
                                        res[f"{f[0]}:{f[1]}"]["reproduced"],
                                        -res[f"{f[0]}:{f[1]}"]["sweep_wall_s"]))
    rows_ = []
    for r, c in forms:
        f = res[f"{r}:{c}"]
        rows_.append(f"| {r} / {c} | {'yes' if f['headline'] else 'no'} | "
                     f"{'yes' if c in FE_COUPLINGS else 'no'} | {f['reproduced']} / 9 "
                     f"| {f['reproduced_beyond_scatter']} / 9 | {f['sweep_wall_s']:.0f} s | "
                     + ("**default**" if pick == (r, c) else "") + " |")
    return pick, rows_


def project_default(g):
    """(ring.flexure, ges.coupling) that `gesopt config` resolves from the built-in defaults."""
    import tempfile
    with tempfile.NamedTemporaryFile("w", suffix=".yaml") as t:
        t.write("model: {}\n")  # nothing set: every key at its built-in default
        t.flush()
        out = subprocess.run([g, "config", t.name, "--json"], capture_output=True, text=True)
    d = json.loads(out.stdout)
    return (d["ring"]["flexure"], d["ges"]["coupling"])


if __name__ == "__main__":
    sys.exit(main())
