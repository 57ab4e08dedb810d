# Errors of a finished run graded on the ground truth of its log.csv (NAME.x_m, NAME.vx_mps, ...;
# target.x_m), not on the vehicles' own estimates (the tactics' diagnostics). Definitions as the
# runner's metrics (src/sim/metrics.h): steady state t >= ss_start_s; radius error: worst vehicle,
# mean |r - R_D| / R_D over its encircling ticks, r the true distance to the target, R_D from its
# r_ref_m column; separation: mean over ticks of the largest |gap - 2 pi / N| between the true
# angles of the N encircling vehicles; formation: mean over the followers of the mean distance of
# each one's true offset from the leader to its slot (dx_ref_m, dy_ref_m); speed: worst follower, |mean true speed - mean
# leader speed| / leader speed (when the leader moves, > 0.01 m/s).
#   awk -F, -f tools/truth_errors.awk -v ss_start_s=70 -v leader=uavL log.csv
# Prints one line: key=value pairs (nan where a key does not apply).
BEGIN { FS = ","; pi = 3.14159265358979 }
NR == 1 {
  for (i = 1; i <= NF; ++i) {
    col[$i] = i
    if ($i ~ /\.x_m$/ && $i != "target.x_m") { name = substr($i, 1, length($i) - 4); names[++nv] = name }
  }
  next
}
function v(key) { return (key in col) ? $(col[key]) : "nan" }
function finite(x) { return x != "nan" && x != "" && x != "-nan" && x != "inf" && x != "-inf" }
{
  t = $(col["t_s"]) + 0
  for (k = 1; k <= nv; ++k) {
    n = names[k]
    if (v(n ".crashed") + 0 > 0.5) crashed[n] = 1
    if (v(n ".mode") == "encircle") encircler[n] = 1
  }
  # Closest pair of flying vehicles, whole run after take-off (airborne: z > 0.2 m).
  for (a = 1; a <= nv; ++a) for (b = a + 1; b <= nv; ++b) {
    za = v(names[a] ".z_m") + 0; zb = v(names[b] ".z_m") + 0
    if (za < 0.2 || zb < 0.2) continue
    dx = v(names[a] ".x_m") - v(names[b] ".x_m"); dy = v(names[a] ".y_m") - v(names[b] ".y_m")
    d = sqrt(dx * dx + dy * dy + (za - zb) ^ 2)
    if (min_pair == "" || d < min_pair) min_pair = d
  }
  if (t < ss_start_s) next
  ne = 0
  for (k = 1; k <= nv; ++k) {
    n = names[k]
    speed[n] += sqrt(v(n ".vx_mps") ^ 2 + v(n ".vy_mps") ^ 2); nspeed[n]++
    rref = v(n ".r_ref_m")
    if ("target.x_m" in col && finite(rref) && (v(n ".mode") == "encircle" || !((n ".dx_ref_m") in col))) {
      dx = v(n ".x_m") - v("target.x_m"); dy = v(n ".y_m") - v("target.y_m")
      r = sqrt(dx * dx + dy * dy)
      rsum[n] += (r > rref ? r - rref : rref - r) / rref; rn[n]++
      ang[++ne] = atan2(dy, dx)
    }
    dxr = v(n ".dx_ref_m")
    if (n != leader && leader != "" && finite(dxr) && v(n ".mode") != "encircle") {
      ex = v(n ".x_m") - v(leader ".x_m") - dxr; ey = v(n ".y_m") - v(leader ".y_m") - v(n ".dy_ref_m")
      fsum[n] += sqrt(ex * ex + ey * ey); fn[n]++; follower[n] = 1
    }
  }
  if (ne >= 2) {
    # Insertion sort of the angles, then the largest deviation of a gap from 2 pi / N.
    for (i = 2; i <= ne; ++i) { x = ang[i]; j = i - 1; while (j >= 1 && ang[j] > x) { ang[j + 1] = ang[j]; --j } ang[j + 1] = x }
    worst = 0
    for (i = 1; i <= ne; ++i) {
      g = (i < ne ? ang[i + 1] - ang[i] : ang[1] + 2 * pi - ang[ne])
      e = g - 2 * pi / ne; if (e < 0) e = -e
      if (e > worst) worst = e
    }
    sepsum += worst; sepn++
  }
}
END {
  rmax = "nan"; for (n in rn) { e = 100 * rsum[n] / rn[n]; if (rmax == "nan" || e > rmax) rmax = e }
  fmax = "nan"; smax = "nan"
  lspeed = (leader in nspeed) ? speed[leader] / nspeed[leader] : 0
  nf = 0; fmean = 0
  for (n in fn) {
    fmean += fsum[n] / fn[n]; nf++
    if (lspeed > 0.01) { e = 100 * (speed[n] / nspeed[n] - lspeed) / lspeed; if (e < 0) e = -e; if (smax == "nan" || e > smax) smax = e }
  }
  if (nf > 0) fmax = fmean / nf
  enc = ""; for (k = 1; k <= nv; ++k) if (names[k] in encircler) enc = enc (enc == "" ? "" : ";") names[k]
  nc = 0; for (n in crashed) nc++
  printf "radius_err_pct=%s sep_err_rad=%s formation_err_m=%s speed_err_pct=%s encirclers=%s crashed=%d min_pair_m=%s\n",
         rmax, (sepn > 0 ? sepsum / sepn : "nan"), fmax, smax, (enc == "" ? "none" : enc), nc, (min_pair == "" ? "nan" : min_pair)
}
