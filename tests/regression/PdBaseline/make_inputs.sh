#!/bin/sh
# Deterministic input traces for the PdBaseline regression cases (POSIX sh + awk).
#   sh make_inputs.sh <case> > inputs.csv
# The traces are committed; this script documents how they were made. After changing one, record
# the case again:  cargo xtask regress --record PdBaseline <case> --inputs <file> [--params <file>] --force
set -eu
case="${1:?usage: make_inputs.sh tracking_no_saturation|saturation_episodes|gain_change}"
awk -v case="$case" 'BEGIN {
  pi = 3.14159265358979323846
  # defaults of modelDescription/PdBaseline.xml, used to scale the traces
  split("62.6 42.0 42.0 26.8 3.4 3.4 1.36", tmax, " ")
  split("900 2500 600 500 50 50 8", kp, " ")
  if (case == "tracking_no_saturation") { n = 500; dt = 0.001; eamp = 0.002; famp = 0.2 }
  else if (case == "saturation_episodes") { n = 1000; dt = 0.001; eamp = 0.02; famp = 0.3 }
  else if (case == "gain_change") { n = 400; dt = 0.0025; eamp = 0.002; famp = 0.1 }
  else { print "unknown case " case > "/dev/stderr"; exit 1 }
  hdr = "time"
  split("q qd q_ref qd_ref tau_ff", grp, " ")
  for (g = 1; g <= 5; g++) for (j = 1; j <= 7; j++) hdr = hdr "," grp[g] "[" j "]"
  if (case == "gain_change") hdr = hdr ",kp[1],kd[1],kp[7]"
  print hdr
  for (k = 0; k < n; k++) {
    t = k * dt
    line = sprintf("%.4f", t)
    for (j = 1; j <= 7; j++) {
      qr[j] = 0.4 * sin(2 * pi * 0.5 * t + j)
      dqr[j] = 0.4 * 2 * pi * 0.5 * cos(2 * pi * 0.5 * t + j)
      # tracking error: amplitude scaled so that kp*e stays below tau_max (no saturation) or,
      # for saturation_episodes, exceeds it in episodes of a few hundred ms
      a = eamp * tmax[j] / kp[j] * 20
      e[j] = a * sin(2 * pi * 2 * t + 0.7 * j)
      de[j] = a * 2 * pi * 2 * cos(2 * pi * 2 * t + 0.7 * j)
      ff[j] = famp * tmax[j] * sin(2 * pi * 1.5 * t + 0.3 * j)
    }
    for (j = 1; j <= 7; j++) line = line sprintf(",%.17g", qr[j] - e[j])
    for (j = 1; j <= 7; j++) line = line sprintf(",%.17g", dqr[j] - de[j])
    for (j = 1; j <= 7; j++) line = line sprintf(",%.17g", qr[j])
    for (j = 1; j <= 7; j++) line = line sprintf(",%.17g", dqr[j])
    for (j = 1; j <= 7; j++) line = line sprintf(",%.17g", ff[j])
    if (case == "gain_change") {
      # gains changed in step mode at t = 0.5 s (tunable parameters)
      if (t < 0.5) line = line ",900,10,8"; else line = line ",450,4,16"
    }
    print line
  }
}'
