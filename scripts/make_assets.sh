#!/usr/bin/env bash
# Regenerates the sample sounds (sox) and speech (espeak-ng) under assets/:
#   assets/sounds/  natural sounds: rain, thunder, birdsong, drone, bell, ocean,
#                   and the paper's six survey sounds (survey_*.wav)
#   assets/speech/  one sentence read 'excited' and 'sad', and painting prompts
# Everything is 16 kHz mono 16-bit, a few seconds long. sox runs in repeatable
# mode (-R) and bash's RANDOM is seeded, so the files are the same each run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
snd="$root/assets/sounds"
sp="$root/assets/speech"
mkdir -p "$snd" "$sp"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
SOX=(sox -R -D -V1)
OUT=(-r 16000 -c 1 -b 16)
RANDOM=7

# clicks N GAP_MAX_MS LEN_S VOL OUT: N short noise clicks at random gaps (crackle, drops).
clicks() {
  local n=$1 gap=$2 len=$3 vol=$4 out=$5 i files=()
  "${SOX[@]}" -n "${OUT[@]}" "$tmp/click.wav" synth 0.004 whitenoise fade q 0 0.004 0.003 vol "$vol"
  for ((i = 0; i < n; i++)); do
    local g=$((RANDOM % gap + 5))
    "${SOX[@]}" "$tmp/click.wav" "$tmp/c$i.wav" pad "0.$(printf %03d "$g")" 0 vol "0.$((RANDOM % 7 + 3))"
    files+=("$tmp/c$i.wav")
  done
  "${SOX[@]}" "${files[@]}" "$tmp/clicks_raw.wav"
  "${SOX[@]}" "$tmp/clicks_raw.wav" "$out" pad 0 "$len" trim 0 "$len"
  rm -f "${files[@]}"
}

# --- natural sounds ---------------------------------------------------------
# Rain: steady hiss (pink noise, upper band) with dense drops.
clicks 120 30 4 0.8 "$tmp/drops.wav"
"${SOX[@]}" -n "${OUT[@]}" "$tmp/hiss.wav" synth 4 pinknoise highpass 800 vol 0.25
"${SOX[@]}" -m "$tmp/hiss.wav" "$tmp/drops.wav" "$snd/rain.wav"
# Thunder: a crack, then a long low rumble that swells and fades.
"${SOX[@]}" -n "${OUT[@]}" "$tmp/crack.wav" synth 0.25 brownnoise lowpass 2500 fade q 0.005 0.25 0.2 vol 0.9
"${SOX[@]}" -n "${OUT[@]}" "$tmp/rumble.wav" synth 4.5 brownnoise lowpass 160 tremolo 0.6 70 fade q 0.4 4.5 2.5 vol 3
"${SOX[@]}" "$tmp/crack.wav" "$tmp/rumble.wav" "$snd/thunder.wav" norm -1
# Birdsong: short high chirps (rising sweeps) with pauses.
"${SOX[@]}" -n "${OUT[@]}" "$tmp/chirp1.wav" synth 0.09 sine 3200-5200 fade q 0.01 0.09 0.03 pad 0 0.07
"${SOX[@]}" -n "${OUT[@]}" "$tmp/chirp2.wav" synth 0.06 sine 4800-3600 fade q 0.01 0.06 0.02 pad 0 0.05
"${SOX[@]}" "$tmp/chirp1.wav" "$tmp/chirp2.wav" "$tmp/chirp1.wav" "$tmp/phrase.wav" pad 0 0.45
"${SOX[@]}" "$tmp/phrase.wav" "$snd/birdsong.wav" repeat 4 vol 0.5 trim 0 3.5
# Low drone: a steady 55 Hz tone with two harmonics, no onsets.
"${SOX[@]}" -n "${OUT[@]}" "$snd/drone.wav" synth 4 sine 55 synth 4 sine mix 110 synth 4 sine mix 165 \
  fade t 0.5 4 0.5 vol 0.5
# Bright bell: three strikes of a high partial-rich tone with a long decay.
"${SOX[@]}" -n "${OUT[@]}" "$tmp/strike.wav" synth 1.2 sine 1760 synth 1.2 sine mix 2640 synth 1.2 sine mix 4400 \
  fade q 0.002 1.2 1.15 vol 0.6
"${SOX[@]}" "$tmp/strike.wav" "$snd/bell.wav" repeat 2
# Ocean waves: low-passed pink noise whose level swells slowly.
"${SOX[@]}" -n "${OUT[@]}" "$snd/ocean.wav" synth 6 pinknoise lowpass 900 tremolo 0.25 85 vol 0.8

# --- the paper's six survey sounds ------------------------------------------
# Drill: a rough, buzzing mid-high motor whine (sawtooth with fast amplitude
# modulation, distorted) over grinding noise, steady.
"${SOX[@]}" -n "${OUT[@]}" "$tmp/whine.wav" synth 3.5 sawtooth 420 synth 3.5 sine amod 47 \
  overdrive 20 highpass 300 vol 0.35
"${SOX[@]}" -n "${OUT[@]}" "$tmp/grind.wav" synth 3.5 whitenoise bandpass 2500 1500 vol 0.25
"${SOX[@]}" -m "$tmp/whine.wav" "$tmp/grind.wav" "$snd/survey_drill.wav"
# Explosion: one very loud low burst with a long decay.
"${SOX[@]}" -n "${OUT[@]}" "$tmp/boom.wav" synth 3.5 brownnoise lowpass 400 fade q 0.003 3.5 3.3 vol 0.9
"${SOX[@]}" "$tmp/boom.wav" "$snd/survey_explosion.wav" pad 0.3 0 trim 0 3.5 norm -0.5
# Fire: soft low roar with many irregular crackles.
clicks 70 60 3.5 1.0 "$tmp/crackle.wav"
"${SOX[@]}" -n "${OUT[@]}" "$tmp/roar.wav" synth 3.5 brownnoise lowpass 700 vol 0.25
"${SOX[@]}" -m "$tmp/roar.wav" "$tmp/crackle.wav" "$snd/survey_fire.wav"
# Raining: broadband hiss with many small drops, quiet.
clicks 160 25 3.5 0.5 "$tmp/raindrops.wav"
"${SOX[@]}" -n "${OUT[@]}" "$tmp/rainhiss.wav" synth 3.5 whitenoise lowpass 7000 highpass 1500 vol 0.12
"${SOX[@]}" -m "$tmp/rainhiss.wav" "$tmp/raindrops.wav" "$snd/survey_raining.wav"
# Thunder: four cracks over a deep rolling rumble.
"${SOX[@]}" -n "${OUT[@]}" "$tmp/roll.wav" synth 3.5 brownnoise lowpass 120 tremolo 1.4 90 \
  fade q 0.3 3.5 1.0 vol 3
"${SOX[@]}" "$tmp/crack.wav" "$tmp/crack2.wav" pad 1.6 0
"${SOX[@]}" "$tmp/crack.wav" "$tmp/crack3.wav" pad 0.8 0
"${SOX[@]}" "$tmp/crack.wav" "$tmp/crack4.wav" pad 2.5 0
"${SOX[@]}" -m "$tmp/roll.wav" "$tmp/crack.wav" "$tmp/crack2.wav" "$tmp/crack3.wav" "$tmp/crack4.wav" "$tmp/thunder6.wav"
"${SOX[@]}" "$tmp/thunder6.wav" "$snd/survey_thunder.wav" trim 0 3.5 norm -2
# Thunderstorm: rumble and heavy rain together.
"${SOX[@]}" "$snd/rain.wav" "$tmp/heavyrain.wav" norm -3
"${SOX[@]}" -m -v 0.6 "$snd/survey_thunder.wav" -v 1 "$tmp/heavyrain.wav" "$tmp/storm.wav"
"${SOX[@]}" "$tmp/storm.wav" "$snd/survey_thunderstorm.wav" trim 0 3.5 norm -1

# Other containers for the reader's tests.
"${SOX[@]}" "$snd/rain.wav" -C 8 "$snd/rain.flac" trim 0 1.5
"${SOX[@]}" "$snd/bell.wav" -C 3 "$snd/bell.ogg" trim 0 1.5

# --- speech (espeak-ng) -----------------------------------------------------
say() {  # say OUT SPEED PITCH AMPLITUDE TEXT [VOICE]
  espeak-ng -v "${6:-en-us}" -s "$2" -p "$3" -a "$4" -w "$tmp/say.wav" "$5"
  "${SOX[@]}" "$tmp/say.wav" "${OUT[@]}" "$1"
}
sentence="we are going to the sea tomorrow"
say "$sp/excited.wav" 240 90 190 "$sentence"
say "$sp/sad.wav" 105 15 70 "$sentence"
say "$sp/neutral.wav" 165 50 120 "$sentence"
# Painting prompts in two voices: promptN.wav in espeak-ng's female en-us+f2
# voice and promptN_m.wav in its default male voice (PocketSphinx's en-us
# model hears the male voice much worse; the tests report both).
# prompts.txt holds the reference transcripts (file<TAB>text).
: >"$sp/prompts.txt"
i=0
for p in "paint a blue sea under a red sky" \
         "a green tree on a yellow field" \
         "a dark stormy night" \
         "paint a happy orange sun" \
         "a calm blue lake" \
         "a sad gray city"; do
  i=$((i + 1))
  say "$sp/prompt$i.wav" 150 50 110 "$p" en-us+f2
  say "$sp/prompt${i}_m.wav" 160 50 110 "$p"
  printf 'prompt%d.wav\t%s\n' "$i" "$p" >>"$sp/prompts.txt"
done
echo "make_assets: wrote $(ls "$snd" | wc -l) sounds and $(ls "$sp" | wc -l) speech files"
