# shakedem: the figures' style, shared by every script of plots/ (each loads
# it with `load "plots/style.gp"` after reading its arguments; shakedem copies
# it to DIR/plots/ beside them). `--style` of the commands sets the variable
# `style` (gnuplot -e "style='paper'"):
#   screen (the default): the size the script asks for, in pixels, 12 pt fonts
#   paper: one column of a journal, 8.6 cm wide at the script's aspect ratio:
#          PNG 1016 px (300 dpi), SVG 325 px (96 px per inch, so 8.6 cm);
#          8 pt fonts, lines of about 0.4 mm, larger markers, no title (the
#          caption goes under the figure in the paper)
# By hand: gnuplot -e "style='paper'" -c plots/onset.gp ...
# Defines:
#   PAPER              1 for the paper style, else 0
#   term(fmt, w, h)    the `set terminal` command (eval it) for "png" or "svg"
#                      of a figure the script draws w x h pixels on screen
#   fig_title(s)       s, or "" in the paper style
#   font_spec(fmt, k)  a font k times the size of the text (",9.6"); `font`
#                      takes a variable, not a call: F = font_spec(fmt, 0.8); ... font F
#   KEY_SPACING        the key's line spacing

STYLE = exists("style") ? style : "screen"
if (STYLE ne "screen" && STYLE ne "paper") {
  print sprintf("plots/style.gp: style = \"%s\" is not a style; allowed: screen, paper", STYLE)
  exit status 2
}
PAPER = STYLE eq "paper" ? 1 : 0
PNGCAIRO = strstrt(GPVAL_TERMINALS, "pngcairo") > 0

# 8.6 cm at 300 dpi and at 96 px/in; pngcairo draws a point of font at 96 dpi.
PAPER_PNG_W = 1016
PAPER_SVG_W = 325
PAPER_FONT_PT = 8
paper_h(w, h, pw) = int(pw * h / w + 0.5)

term_png(w, h) = !PAPER \
  ? sprintf("set terminal pngcairo size %d,%d enhanced font 'Sans,12' linewidth 1.5", w, h) \
  : sprintf("set terminal pngcairo size %d,%d enhanced font 'Sans,%.4g' linewidth 3.2 pointscale 2.4 dashlength 1.5", \
            PAPER_PNG_W, paper_h(w, h, PAPER_PNG_W), PAPER_FONT_PT * 300.0 / 96.0)
term_gd(w, h) = !PAPER \
  ? sprintf("set terminal png size %d,%d enhanced font 'Sans,12'", w, h) \
  : sprintf("set terminal png size %d,%d enhanced font 'Sans,%.4g' linewidth 3", \
            PAPER_PNG_W, paper_h(w, h, PAPER_PNG_W), PAPER_FONT_PT * 300.0 / 72.0)
term_svg(w, h) = !PAPER \
  ? sprintf("set terminal svg size %d,%d enhanced font 'Sans,12' linewidth 1.5 background 'white'", w, h) \
  : sprintf("set terminal svg size %d,%d enhanced font 'Sans,%.4g' linewidth 1 background 'white'", \
            PAPER_SVG_W, paper_h(w, h, PAPER_SVG_W), PAPER_FONT_PT * 96.0 / 72.0)
term(fmt, w, h) = fmt eq "png" ? (PNGCAIRO ? term_png(w, h) : term_gd(w, h)) : term_svg(w, h)

fig_title(s) = PAPER ? "" : s
# The font size [the terminal's points] of `fmt`'s text, times k: font_spec(fmt, 0.8) = ",9.6"
font_size(fmt) = !PAPER ? 12 : fmt eq "png" ? PAPER_FONT_PT * (PNGCAIRO ? 300.0 / 96.0 : 300.0 / 72.0) \
                                          : PAPER_FONT_PT * 96.0 / 72.0
font_spec(fmt, k) = sprintf(",%.3g", k * font_size(fmt))
KEY_SPACING = PAPER ? 1.0 : 1.15

# A key to the right of the plot, as narrow as its titles: gnuplot's own
# estimate of a key's width is about twice the text's. key_right(chars) is the
# plot's right edge [screen fraction] that leaves room for titles of at most
# `chars` characters; then
#   set rmargin at screen key_right(n)
#   set key at screen key_right(n) + KEY_GAP, graph 1 left top Left reverse
max2(a, b) = a > b ? a : b
CHAR_W = PAPER ? 0.0185 : 0.0105
KEY_GAP = 0.015
key_right(chars) = 1 - KEY_GAP - (chars + 4.5) * CHAR_W
