#!/usr/bin/env bash
# Rebuilds assets/DejaVuSans-subset.ttf, the font the figures are drawn with, from DejaVu Sans
# 2.37 (https://dejavu-fonts.github.io; licence in assets/DejaVuSans-LICENSE.txt):
#   tools/subset_font.sh path/to/DejaVuSans.ttf
# Kept: Basic Latin, Latin-1, combining diacritical marks (ẋ, ϑ̇), Greek, general punctuation,
# super- and subscripts, letterlike symbols, arrows and mathematical operators, with every
# layout feature; hinting is dropped (the rasteriser, ab_glyph, does not use it). About 100 KB
# instead of 760 KB; the glyph outlines, hence the figures, are unchanged.
# Needs fontTools (`pip install fonttools`).
set -euo pipefail
cd "$(dirname "$0")/.."
pyftsubset "$1" \
    --unicodes="U+0020-007E,U+00A0-00FF,U+0300-036F,U+0370-03FF,U+2000-206F,U+2070-209F,U+2100-214F,U+2190-21FF,U+2200-22FF" \
    --layout-features='*' --no-hinting --drop-tables+=FFTM \
    --output-file=assets/DejaVuSans-subset.ttf
