#!/bin/bash
# 30-run ensembles: base 462b5fa against issue39, each on its own config
cd /work/wt39
E="python3 bench/ensemble.py --runs 30 --jobs 2"
B=base=@/tmp/base462/build/gesopt:/tmp/base462/configs/default.yaml
N=new=@/tmp/new39/gesopt:/tmp/new39/default.yaml
$E --support ges --load 1000 --speed 10000 --csv /tmp/ens/ref_default.csv $B $N > /tmp/ens/ref_default.txt 2>&1
for fr in 600 1000 1400; do for n in 6000 10000 14000; do
  [ $fr = 1000 ] && [ $n = 10000 ] && continue
  $E --support ges --load $fr --speed $n --csv /tmp/ens/env_${fr}_${n}.csv $B $N > /tmp/ens/env_${fr}_${n}.txt 2>&1
done; done
$E --support rigid --load 1000 --speed 10000 --csv /tmp/ens/ref_rigid.csv $B $N > /tmp/ens/ref_rigid.txt 2>&1
M1=base=@/tmp/base462/build/gesopt:/tmp/ens/base_modal.yaml
M2=new=@/tmp/new39/gesopt:/tmp/ens/new_modal.yaml
$E --support ges --load 1000 --speed 10000 --csv /tmp/ens/ref_modal.csv $M1 $M2 > /tmp/ens/ref_modal.txt 2>&1
echo done > /tmp/ens/DONE
