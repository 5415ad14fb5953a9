#!/usr/bin/env bash
# Generates the sample target images in assets/targets/ with ffmpeg's lavfi
# `geq` filter (per-pixel expressions; no external artwork). 512 x 410 px: the
# default canvas's 1.25 : 1 aspect. Deterministic: the same ffmpeg gives the
# same bytes. Usage: scripts/make_targets.sh [OUTPUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/assets/targets}"
mkdir -p "$out"
size=512x410

# render NAME R G B: each channel an expression of X, Y, W, H (0..255).
render() {
  local name="$1" r="$2" g="$3" b="$4"
  ffmpeg -hide_banner -loglevel error -y -f lavfi -i "color=c=black:s=$size:d=1,format=rgb24" \
    -vf "geq=r='$r':g='$g':b='$b'" -frames:v 1 -fflags +bitexact -flags +bitexact \
    -pix_fmt rgb24 "$out/$name.png"
  echo "make_targets: $out/$name.png"
}

# Sunset over the sea: a graded sky, a sun disc with a glow, the horizon at
# 55 % of the height, a dark sea with a broken reflection under the sun.
hz='(0.55*H)'
sun='hypot(X-0.62*W,Y-0.40*H)'
sky_t="(Y/$hz)"
glow="exp(-pow($sun/(0.25*W),2))"
refl="lt(abs(X-0.62*W),(0.03*W+0.12*W*(Y-$hz)/(H-$hz)))*gt(sin(Y*0.45+X*0.05),0.2)"
render sunset \
  "if(lt(Y,$hz),if(lt($sun,0.075*W),255,min(255,255*(0.40+0.55*$sky_t)+60*$glow)),if($refl,235,25+30*(Y-$hz)/(H-$hz)))" \
  "if(lt(Y,$hz),if(lt($sun,0.075*W),215,255*(0.12+0.45*pow($sky_t,2))+70*$glow),if($refl,150,40+35*(Y-$hz)/(H-$hz)))" \
  "if(lt(Y,$hz),if(lt($sun,0.075*W),110,255*(0.42-0.30*$sky_t)+20*$glow),if($refl,70,95+25*(Y-$hz)/(H-$hz)))"

# A few colored shapes on a warm white ground: a red disc, a blue square,
# a yellow triangle and a green bar.
disc="lt(hypot(X-0.28*W,Y-0.35*H),0.15*W)"
square="between(X,0.55*W,0.85*W)*between(Y,0.12*H,0.50*H)"
tri="gt(Y,0.58*H)*lt(Y,0.92*H)*lt(abs(X-0.40*W),(Y-0.58*H)*0.9)"
bar="between(X,0.62*W,0.92*W)*between(Y,0.66*H,0.78*H)"
render shapes \
  "if($disc,210,if($square,30,if($tri,240,if($bar,40,245))))" \
  "if($disc,40,if($square,70,if($tri,200,if($bar,150,238))))" \
  "if($disc,35,if($square,170,if($tri,40,if($bar,70,225))))"

# A landscape: blue sky, far and near hills, a brown field and a tree.
hill1="gt(Y,H*(0.48+0.06*sin(X/W*6.3+1.0)))"
hill2="gt(Y,H*(0.62+0.05*sin(X/W*9.0+2.5)))"
field="gt(Y,0.82*H)"
crown="lt(hypot(X-0.75*W,Y-0.52*H),0.07*W)"
trunk="between(X,0.74*W,0.76*W)*between(Y,0.55*H,0.70*H)"
render landscape \
  "if($crown,30,if($trunk,90,if($field,140,if($hill2,70,if($hill1,110,120+80*Y/H)))))" \
  "if($crown,95,if($trunk,60,if($field,100,if($hill2,140,if($hill1,160,170+60*Y/H)))))" \
  "if($crown,40,if($trunk,30,if($field,60,if($hill2,50,if($hill1,120,235)))))"
