#!/usr/bin/env bash
# The paper's rendered occlusion picture for the simulator model (issue 17, item 2): one
# held-out validation clip at one instant, the shipped model's sampled poses (grey dots, one per
# joint and sample) and modes (ghosts) at +40 ms and at +400 ms, with the left hip and knee
# (UpperLeg_L, LowerLeg_L) seen, and occluded over the whole 2 s history (`render
# --occlude-joints`, the same occlusion as `evaluate --occlude-joints` of occlusion_figure.sh)
# with Motron taking them as the identity (the default) and as the last value seen
# (`--occluded-input last-seen`). With the leg seen the input convention does not apply (no
# joint is occluded), so the seen panel stands for both inputs; the script checks that the two
# renders are the same picture. The fast preset at twice the size, shrunk by 2 here, stands in
# for the quality preset's multisampling. Writes one composed PNG per horizon,
# docs/figures/occluded_leg_samples_{40,400}ms.png (panels: seen | occluded, identity input |
# occluded, last value seen; each a crop around the human of a 1920x1440 frame, shrunk to 340x420), and the
# full frames into OUT_DIR. The reading is docs/results_parts/occlusion_pictures.md.
#   bash scripts/occlusion_pictures.sh OUT_DIR
# Environment: CKPT (default models/motron_sim_bandai.ckpt), CONFIG (configs/sim_bandai_holdout.yaml,
# whose val_data hold the clip), CLIP_NAME (dataset-2_walk_normal_001, a walk), AT_MS (3000: a
# full 2 s history inside the clip), SAMPLES (40), SEED (1), MOTRON_SIM (./build/motron-sim),
# PYTHON (/usr/bin/python3, with Pillow, for the composition).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:?usage: scripts/occlusion_pictures.sh OUT_DIR}"
B="${MOTRON_SIM:-./build/motron-sim}"
CKPT="${CKPT:-models/motron_sim_bandai.ckpt}"
CONFIG="${CONFIG:-configs/sim_bandai_holdout.yaml}"
CLIP_NAME="${CLIP_NAME:-dataset-2_walk_normal_001}"
AT_MS="${AT_MS:-3000}"
SAMPLES="${SAMPLES:-40}"
SEED="${SEED:-1}"
PY="${PYTHON:-/usr/bin/python3}"
JOINTS=UpperLeg_L,LowerLeg_L
mkdir -p "$OUT" docs/figures
CLIP=$("$PY" scripts/val_clips.py "$CONFIG" | grep -F "/$CLIP_NAME." | head -n 1 || true)
[ -n "$CLIP" ] || { echo "occlusion_pictures.sh: $CLIP_NAME is not a validation clip of $CONFIG" >&2; exit 1; }
render() {  # NAME HORIZON_MS [extra options...]
  local name=$1 h=$2
  shift 2
  "$B" render --clip "$CLIP" --checkpoint "$CKPT" --out "$OUT/$name" --from-ms "$AT_MS" \
    --to-ms "$AT_MS" --width 1920 --height 1440 --preset fast --horizons-ms "$h" \
    --samples "$SAMPLES" --seed "$SEED" "$@" > "$OUT/$name.log" 2>&1 ||
    { echo "render failed: see $OUT/$name.log" >&2; exit 1; }
}
for h in 40 400; do
  render "seen_$h" "$h"
  render "seen_last-seen_$h" "$h" --occluded-input last-seen
  cmp -s "$OUT/seen_$h/frame_00000.png" "$OUT/seen_last-seen_$h/frame_00000.png" ||
    { echo "occlusion_pictures.sh: with nothing occluded the input convention changed the picture" >&2; exit 1; }
  render "identity_$h" "$h" --occlude-joints "$JOINTS"
  render "last-seen_$h" "$h" --occlude-joints "$JOINTS" --occluded-input last-seen
done
"$PY" - "$OUT" "$SAMPLES" <<'PY'
import sys
from PIL import Image, ImageDraw, ImageFont
out, samples = sys.argv[1], sys.argv[2]
# The tracking camera keeps the human's centre of mass in the middle of the frame: this box
# holds the human, the +400 ms ghosts ahead of it and the samples, without the overlay text.
box = (600, 320, 1280, 1160)
panels = [("seen", "left leg seen"),
          ("identity", "left leg occluded, identity input"),
          ("last-seen", "left leg occluded, last value seen")]
font = ImageFont.load_default()
for h in (40, 400):
    crops = [Image.open(f"{out}/{name}_{h}/frame_00000.png").convert("RGB").crop(box)
             .resize((340, 420), Image.LANCZOS) for name, _ in panels]
    w, ht = crops[0].size
    cap = 18
    sheet = Image.new("RGB", (len(crops) * w + (len(crops) - 1) * 2, ht + 2 * cap), (20, 20, 20))
    d = ImageDraw.Draw(sheet)
    d.text((4, 3), f"+{h} ms: {samples} sampled poses (grey dots) and the modes (ghosts); "
                    "red: the occluded hip and knee", fill=(230, 230, 230), font=font)
    for i, (im, (_, label)) in enumerate(zip(crops, panels)):
        x = i * (w + 2)
        sheet.paste(im, (x, 2 * cap))
        d.text((x + 4, cap + 3), label, fill=(230, 230, 230), font=font)
    path = f"docs/figures/occluded_leg_samples_{h}ms.png"
    sheet.save(path, optimize=True)
    print("wrote", path)
PY
