#!/bin/sh
# colordist.sh: `make bench-colordist`: colour distance on log(1+c) against linear c, literal
# filter, sigma_c sweep, on the tracer scenes (make testdata). Prints every run, then per scene
# the best sigma of each distance and both at the default sigma_c = 1; the "#" lines check the
# library (reference and fast path, log and linear) against the loop of colordist.c.
# Usage: colordist.sh BIN TESTDATA_DIR
bin=$1 dir=$2
for s in box atrium shadows sky glossy; do
    for n in 4 16; do
        [ -f "$dir/${s}_${n}spp.exr" ] && [ -f "$dir/${s}_ref.exr" ] || continue
        echo "== ${s}_${n}spp"
        "$bin" "$dir/${s}_${n}spp.exr" "$dir/${s}_ref.exr" ||
            echo "FAILED: the library differs from the loop here by more than 1e-5 of the range"
    done
done | tee "${TMPDIR:-/tmp}/colordist.$$"
echo
echo "scene          best linear (sigma relMSE SSIM)   best log (sigma relMSE SSIM)   at sigma 1: linear / log relMSE"
awk '/^== / { sc = $2; next }
     /^(linear|log) / { k = sc SUBSEP $1
         if (!(k in best) || $4 < best[k]) { best[k] = $4; bs[k] = $2; bss[k] = $6 }
         if ($2 == 1) at1[k] = $4; seen[sc] = 1; order[sc] = ++n }
     END { for (sc in seen) {
         l = sc SUBSEP "linear"; g = sc SUBSEP "log"
         printf "%-14s %6s %.5f %.4f            %6s %.5f %.4f          %.5f / %.5f\n", sc, bs[l],
             best[l], bss[l], bs[g], best[g], bss[g], at1[l], at1[g] } }' \
    "${TMPDIR:-/tmp}/colordist.$$" | sort
rm -f "${TMPDIR:-/tmp}/colordist.$$"
