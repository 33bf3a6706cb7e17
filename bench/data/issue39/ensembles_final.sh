#!/bin/bash
# final defaults (windows 3, measure_last_block false): the frozen binary with the two keys set
cd /work/wt39
E="python3 bench/ensemble.py --jobs 2"
K=final=@/tmp/new39/gesopt:/tmp/ens/final_default.yaml
B=base=@/tmp/base462/build/gesopt:/tmp/base462/configs/default.yaml
$E --runs 30 --support ges --load 1000 --speed 10000 --csv /tmp/ens/f_ref_default.csv $K > /tmp/ens/f_ref_default.txt 2>&1
for pt in "600 6000" "600 10000" "1000 14000" "1400 6000" "1400 10000" "1400 14000"; do set -- $pt
  $E --runs 30 --support ges --load $1 --speed $2 --csv /tmp/ens/f_env_$1_$2.csv $K > /tmp/ens/f_env_$1_$2.txt 2>&1
done
$E --runs 20 --support rigid --load 1000 --speed 10000 --csv /tmp/ens/f_ref_rigid.csv $B $K > /tmp/ens/f_ref_rigid.txt 2>&1
$E --runs 20 --support ges --load 1000 --speed 10000 --csv /tmp/ens/f_ref_modal.csv base=@/tmp/base462/build/gesopt:/tmp/ens/base_modal.yaml final=@/tmp/new39/gesopt:/tmp/ens/final_modal.yaml > /tmp/ens/f_ref_modal.txt 2>&1
echo done > /tmp/ens/DONE2
