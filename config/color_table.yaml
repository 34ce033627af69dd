# Colour table (slat::perception::preprocessing::ColorTable): full-range YUV,
# as the NAO's YUYV (a JPEG's YCbCr). Expanded on load into a 64^3 lookup.
# Order: white, then field, then black; everything else is 'other'.
# Checked with slat-colortable (--real 1 2 3 4 5 --render) on the sim's
# renders and the five real NAO v6 images: carpet U 81-124, V 96-130 there
# (sunlit patches reach Y 240 with a faint tint, hence white's chroma cone;
# U <= 122 with V <= 130 keeps grey floor (126, 134) and robots out).
field:                 # carpet green: a box in U and V, with a brightness range
  u: [78, 122]
  v: [92, 130]
  y: [19, 250]
  chroma_min: 10       # max(|U-128|, |V-128|) at least this: carpet 17-22 at its 5th percentile (real and rendered),
                       #   the dark curtain and grey floor beyond the real carpet 8-12 at their median. The
                       #   table's cells are 4 wide, so 8-10 act alike; 11-14 (cells of 14) lose the
                       #   pixels where lines and robots blend into the carpet (fewer line candidates)
white:                 # chroma = max(|U-128|, |V-128|), allowed chroma linear in Y
  y_min: 165
  chroma_at_y_min: 5
  chroma_at_255: 13
black:
  y_max: 55
  chroma_max: 20
