#!/usr/bin/env bash
# Generates the speech-tone set of docs/guidance.md#speech-tone-on-held-out-voices:
# four tones (excited, angry, calm, sad) read by ten espeak-ng voices, two
# sentences each (80 recordings, 16 kHz mono). A tone is an acted style in
# the directions the emotional-speech literature reports (Scherer 2003;
# Juslin & Laukka 2003): excited high, fast and loud; angry loud and fast at
# a moderately raised pitch; calm soft, slower and lower; sad lowest, slowest
# and softest. Each recording jitters the tone's rate, pitch and amplitude by
# a deterministic offset of its indices (no random draws), so no two are alike.
# Voices 1-5 are the design split, 6-10 the held-out split (the prosody model
# may be shaped on the design voices only). manifest.tsv: file, tone, split, voice.
#
#   scripts/make_speech_tone_set.sh OUT_DIR
set -euo pipefail
out="${1:?usage: make_speech_tone_set.sh OUT_DIR}"
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
voices=(en-us en-gb en-us+f2 en-us+m3 en-gb-x-gbclan en-gb-scotland en-us+f4 en-029 en-us+m7 en-gb-x-rp)
texts=("the boat drifted along the quiet river at dawn" "we found the old house at the end of the road")
tones=(excited angry calm sad)
# rate [wpm], pitch [0-99], amplitude [0-200] of each tone.
rate=(200 175 135 105)
pitch=(80 55 40 22)
amp=(170 190 100 70)
manifest="$out/manifest.tsv"
: >"$manifest"
for vi in "${!voices[@]}"; do
  split=design
  [ "$vi" -ge 5 ] && split=heldout
  for ti in "${!tones[@]}"; do
    for si in "${!texts[@]}"; do
      j=$(((vi * 37 + ti * 11 + si * 23) % 9 - 4)) # -4..4
      f="${tones[ti]}_v$((vi + 1))_s$((si + 1)).wav"
      espeak-ng -v "${voices[vi]}" -s $((rate[ti] + 3 * j)) -p $((pitch[ti] + j)) -a $((amp[ti] + 3 * j)) \
        -w "$tmp/say.wav" "${texts[si]}"
      sox -R -D -V1 "$tmp/say.wav" -r 16000 -c 1 -b 16 "$out/$f"
      printf '%s\t%s\t%s\t%s\n' "$f" "${tones[ti]}" "$split" "${voices[vi]}" >>"$manifest"
    done
  done
done
echo "make_speech_tone_set: wrote $(wc -l <"$manifest") recordings and $manifest"
