// Figures fit for a paper, as the program draws them (read back from the SVGs
// gnuplot writes): the onset figures' key beside the plot and narrow, the
// Gamma = 1 line drawn before (behind) every point, one marker per protocol,
// the bisection's bracket as error bars (and none without it); `--style paper`
// gives a single column's canvas with a larger font, a bad --style exits 2; the
// reports print numbers in their shortest form (2e-06) or to their precision.
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"
#include "figure_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::ScratchDir;

// A sweep of two sizes and two protocols at one amplitude, with a coarse
// bisection (1 Hz): each series one point, its bracket wide enough to see;
// then `plot DIR` draws its figures and writes index.html.
fs::path sweep(const ScratchDir& dir) {
  const fs::path out = dir / "sweep";
  const auto r = cli_test::run({"sweep", "--balls", "1,2", "--amplitudes", "3e-3", "--protocols", "ramp,paper",
                                "--tolerance", "1", "--out", out.string()},
                               dir.path());
  EXPECT_EQ(r.code, 0) << r.err;
  const auto p = cli_test::run({"plot", out.string()}, dir.path());  // the figures and index.html
  EXPECT_EQ(p.code, 0) << p.err;
  return out;
}

double svg_number(const std::string& svg, const std::string& attribute) {
  return std::stod(figure_test::attribute(svg, attribute));
}

// Where the group of the plot titled `title` starts (npos if none).
std::size_t group_of(const std::string& svg, const std::string& title) {
  const std::size_t t = svg.find("><title>" + title + "</title>");
  return t == std::string::npos ? t : svg.rfind("<g id=\"gnuplot_plot_", t);
}

// The x of the key's text `title` (its <g transform="translate(x,y)">).
double key_text_x(const std::string& svg, const std::string& title) {
  const std::size_t t = svg.find(">" + title + "</tspan>");
  if (t == std::string::npos) return NAN;
  const std::size_t g = svg.rfind("<g transform=\"translate(", t);
  return std::stod(svg.substr(g + 24));
}

// The point symbols (#gpPtK) used between `from` and `to`.
std::set<std::string> symbols(const std::string& svg, std::size_t from, std::size_t to) {
  std::set<std::string> out;
  const std::string use = "<use xlink:href='#gpPt";
  for (std::size_t k = svg.find(use, from); k != std::string::npos && k < to; k = svg.find(use, k + 1))
    out.insert(svg.substr(k + use.size() - 4, svg.find('\'', k + use.size()) - (k + use.size() - 4)));
  return out;
}

// Segments "M x0,y0 L x1,y1" longer than a pixel between `from` and `to`: the
// error bars (one point per series: no line joins two).
int bars(const std::string& svg, std::size_t from, std::size_t to) {
  int n = 0;
  for (std::size_t k = svg.find("<path", from); k != std::string::npos && k < to; k = svg.find("<path", k + 1)) {
    const std::string d = figure_test::svg_attribute(svg, k, "d");
    if (d.find('M') == std::string::npos || d.find('Z') != std::string::npos) continue;
    const std::vector<double> v = figure_test::svg_numbers(d);
    for (std::size_t i = 0; i + 3 < v.size(); i += 4)
      if (std::hypot(v[i + 2] - v[i], v[i + 3] - v[i + 1]) > 1.0) ++n;
  }
  return n;
}

// The data's groups: after the reference line's, before the key's first entry.
std::pair<std::size_t, std::size_t> data_groups(const std::string& svg) {
  return {svg.find("<g id=\"gnuplot_plot_", group_of(svg, "Γ = 1") + 1), group_of(svg, "N = 1")};
}

TEST(CliFigureStyle, OnsetKeyBesideThePlotReferenceBehindOneMarkerPerProtocolBracketsAsBars) {
  ScratchDir dir;
  const fs::path out = sweep(dir);
  const std::string svg = figure_test::slurp(out / "onset_gamma.svg");
  const figure_test::SvgPlot plot = figure_test::read_gnuplot_svg(svg);
  const double width = svg_number(svg, "width");
  ASSERT_GT(plot.right - plot.left, 0.5 * width);  // the plot takes most of the width
  // The key: one entry per size, per protocol and the reference, all right of
  // the frame, in at most a fifth of the width (not a third, half of it empty).
  for (const char* title : {"Γ = 1", "N = 1", "N = 2", "ramp", "paper"}) {
    SCOPED_TRACE(title);
    const double x = key_text_x(svg, title);
    EXPECT_GT(x, plot.right);
    EXPECT_LT(x, width);
  }
  EXPECT_LE(width - plot.right, 0.2 * width);
  EXPECT_EQ(svg.find("N = 1, ramp"), std::string::npos);  // not one entry per series

  // The reference line is drawn first: no point symbol before its group
  // (after the symbols' definitions).
  const std::size_t reference = group_of(svg, "Γ = 1");
  ASSERT_NE(reference, std::string::npos);
  EXPECT_EQ(symbols(svg, svg.find("</defs>"), reference).size(), 0u);
  const auto [data_begin, data_end] = data_groups(svg);
  ASSERT_LT(reference, data_begin);
  ASSERT_LT(data_begin, data_end);
  EXPECT_GE(symbols(svg, data_begin, data_end).size(), 2u);

  // One marker per protocol (the key's samples), the same for both sizes' fills.
  const auto ramp = symbols(svg, group_of(svg, "ramp"), group_of(svg, "paper"));
  const auto paper = symbols(svg, group_of(svg, "paper"), svg.size());
  ASSERT_EQ(ramp.size(), 1u);
  ASSERT_EQ(paper.size(), 1u);
  EXPECT_NE(*ramp.begin(), *paper.begin());

  // Error bars from the bracket: a horizontal and a vertical one per point ...
  const int with_bracket = bars(svg, data_begin, data_end);
  EXPECT_GE(with_bracket, 4) << "2 sizes x 2 protocols, one point each";
  // ... and none where the table has no bracket.
  std::string csv;
  for (const std::string& line : cli_test::lines_of(cli_test::read_file(out / "onset.csv"))) {
    std::size_t c = 0;
    for (int k = 0; k < 7 && c != std::string::npos; ++k) c = line.find(',', c + 1);
    const std::size_t e = line.find(',', c + 1);
    csv += (line.starts_with("balls,") ? line : line.substr(0, c + 1) + line.substr(e)) + "\n";
  }
  cli_test::write_file(out / "onset.csv", csv);
  const auto r = cli_test::run({"plot", out.string()}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string bare = figure_test::slurp(out / "onset_gamma.svg");
  const auto [bare_begin, bare_end] = data_groups(bare);
  EXPECT_EQ(bars(bare, bare_begin, bare_end), 0);
  EXPECT_GE(symbols(bare, bare_begin, bare_end).size(), 2u);  // the points are still there
}

TEST(CliFigureStyle, PaperStyleIsOneColumnWithALargerFontAndABadStyleExitsTwo) {
  ScratchDir dir;
  const fs::path out = sweep(dir);
  const std::string screen = figure_test::slurp(out / "onset_gamma.svg");
  const std::string html = figure_test::slurp(out / "index.html");

  auto r = cli_test::run({"plot", out.string(), "--style", "poster"}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(cli_test::count_lines(r.err), 1) << r.err;
  for (const char* word : {"--style", "poster", "screen", "paper"}) EXPECT_NE(r.err.find(word), std::string::npos) << r.err;
  EXPECT_EQ(figure_test::slurp(out / "onset_gamma.svg"), screen);  // nothing redrawn
  EXPECT_EQ(figure_test::slurp(out / "index.html"), html);

  r = cli_test::run({"plot", out.string(), "--style", "paper"}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string paper = figure_test::slurp(out / "onset_gamma.svg");
  // 8.6 cm: 325 px at 96 px per inch; the PNG 1016 px at 300 dpi.
  EXPECT_EQ(svg_number(paper, "width"), 325);
  EXPECT_LT(svg_number(paper, "height"), svg_number(screen, "height"));
  EXPECT_EQ(figure_test::png_info(out / "onset_gamma.png").width, 1016u);
  // The font relative to the figure: 8 pt on 8.6 cm (10.67 px of 325), 2.7
  // times the screen's 12 px of 1000.
  const double font_screen = svg_number(screen, "font-size") / svg_number(screen, "width");
  const double font_paper = svg_number(paper, "font-size") / svg_number(paper, "width");
  EXPECT_GT(font_paper, 2.5 * font_screen) << font_paper << " vs " << font_screen;
  EXPECT_TRUE(fs::exists(out / "plots" / "style.gp"));

  // Every command that draws takes it (one option, registered once per command).
  for (const char* command : {"collide", "onset", "run", "sweep", "states", "reproduce", "plot"}) {
    r = cli_test::run({command, "--help"}, dir.path());
    EXPECT_NE(r.out.find("--style"), std::string::npos) << command;
  }
  const fs::path coll = dir / "coll";
  r = cli_test::run({"collide", "--speed", "0.1", "--out", coll.string(), "--style", "paper"}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(svg_number(figure_test::slurp(coll / "collision_restitution.svg"), "width"), 325);
  // A column run's heights and snapshots too: one column wide, the magnification kept in the title.
  const fs::path run = dir / "run";
  r = cli_test::run({"run", "--balls", "4", "--amplitude", "2e-3", "--frequency", "15", "--duration", "0.1",
                     "--protocol", "paper", "--snapshots", "0,0.05,0.1", "--out", run.string(), "--style", "paper"},
                    dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"run_heights.svg", "snapshots.svg"})
    EXPECT_EQ(svg_number(figure_test::slurp(run / f), "width"), 325) << f;
  EXPECT_NE(figure_test::slurp(run / "snapshots.svg").find("gaps between balls drawn"), std::string::npos);
}

TEST(CliFigureStyle, ReportsPrintNumbersShortestOrToTheirPrecision) {
  ScratchDir dir;
  // A bed's facts (run.json holds 17 digits: dt_s = 1.9999999999999999e-06).
  const fs::path bed = dir / "bed";
  auto r = cli_test::run({"run", "--scenario", "bed", "--grains", "100", "--frequency", "20", "--duration", "0.05",
                          "--dt", "2e-6", "--out", bed.string(), "--no-figures"},
                         dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(cli_test::read_file(bed / "run.json").find("1.9999999999999999e-06"), std::string::npos);
  const std::string html = cli_test::read_file(bed / "index.html");
  EXPECT_NE(html.find("<tr><td>dt_s</td><td>2e-06</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>duration_s</td><td>0.05</td></tr>"), std::string::npos);
  EXPECT_EQ(html.find("1.9999999999999999e-06"), std::string::npos);

  // The onset table: f_c to the leading digit of its bracket (1 Hz wide at most: no hundredths).
  const fs::path out = sweep(dir);
  const std::string page = cli_test::read_file(out / "index.html");
  const std::size_t table = page.find("<table class=\"onset\">");
  ASSERT_NE(table, std::string::npos);
  const std::size_t row = page.find("<tr><td>1</td><td>3</td><td>ramp</td><td class=\"num\">", table);
  ASSERT_NE(row, std::string::npos) << page.substr(table, 800);
  const std::size_t b = page.find('>', page.find("class=\"num\"", row)) + 1;
  const std::string f_c = page.substr(b, page.find('<', b) - b);
  const std::size_t dot = f_c.find('.');
  EXPECT_TRUE(dot == std::string::npos || f_c.size() - dot - 1 <= 1) << f_c;
}

}  // namespace
