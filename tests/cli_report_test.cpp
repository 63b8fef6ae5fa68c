// The report checked the way a person would: DIR/index.html rendered by
// headless Chromium (Debian packages chromium and chromium-driver, installed
// by `make test`), with every figure loaded, every local link resolving and
// nothing fetched from the network. `reproduce` (on a coarse scenario, so that
// it takes seconds) writes every figure and the report.
//
// The page records in <body data-images-loaded="k/n"> how many of its n
// images loaded; Chromium's --dump-dom shows it after the load event.
#include <sstream>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"
#include "figure_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::ScratchDir;

std::string chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    if (const std::string p = figure_test::find_program(name); !p.empty()) return p;
  return "";
}

// The DOM of `html` after loading, as headless Chromium has it.
std::string rendered_dom(const fs::path& html, const fs::path& scratch) {
  const fs::path profile = scratch / "chromium-profile", dom = scratch / "dom.html";
  fs::create_directories(profile);
  const int code = figure_test::run_program(
      {chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
       "--disable-background-networking", "--disable-component-update", "--disable-sync", "--disable-extensions",
       "--user-data-dir=" + profile.string(), "--virtual-time-budget=5000", "--dump-dom",
       "file://" + fs::absolute(html).string()},
      dom);
  EXPECT_EQ(code, 0) << "chromium failed on " << html;
  return figure_test::slurp(dom);
}

// The TOML text with `key = value` on the line that sets key.
std::string with_value(const std::string& toml, const std::string& key, const std::string& value) {
  std::istringstream in(toml);
  std::string out;
  for (std::string line; std::getline(in, line);)
    out += (line.rfind(key + " = ", 0) == 0 ? key + " = " + value : line) + "\n";
  return out;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto k = text.find(what); k != std::string::npos; k = text.find(what, k + 1)) ++n;
  return n;
}

// The page in DIR loads all its images in the browser; every local link resolves.
void expect_report_renders(const fs::path& dir, const fs::path& scratch, int images) {
  const std::string html = figure_test::slurp(dir / "index.html");
  EXPECT_EQ(count(html, "<img "), images);
  for (const std::string& l : figure_test::local_links(html)) EXPECT_TRUE(fs::exists(dir / l)) << "broken link " << l;
  EXPECT_TRUE(figure_test::remote_references(html).empty());
  ASSERT_FALSE(chromium().empty()) << "headless Chromium is needed: apt-get install chromium chromium-driver "
                                      "(`make test` installs it)";
  const std::string dom = rendered_dom(dir / "index.html", scratch);
  const std::string loaded = std::to_string(images) + "/" + std::to_string(images);
  EXPECT_NE(dom.find("data-images-loaded=\"" + loaded + "\""), std::string::npos)
      << "not every image loaded; the page says: "
      << (dom.find("data-images-loaded") == std::string::npos ? "nothing (the script did not run)"
                                                               : dom.substr(dom.find("data-images-loaded"), 30));
}

TEST(SlowReportInBrowser, RunFolder) {
  ScratchDir dir;
  const fs::path out = dir / "run";
  const auto r = cli_test::run({"run", "--balls", "4", "--amplitude", "2e-3", "--frequency", "15", "--duration", "0.1",
                                "--protocol", "paper", "--snapshots", "0,0.05,0.1", "--out", out.string()},
                               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_report_renders(out, dir.path(), 2);
}

TEST(SlowReportInBrowser, ReproduceWritesEveryFigureAndTheReport) {
  ScratchDir dir;
  // The default scenario, coarser: 2 Hz bisection, dt = 4 us, a fast chirp.
  std::string toml = cli_test::run({"scenario"}, dir.path()).out;
  toml = with_value(toml, "tolerance_hz", "2");
  toml = with_value(toml, "dt_s", "4e-6");
  toml = with_value(toml, "chirp_rate_hz_s", "2");
  cli_test::write_file(dir / "coarse.toml", toml);
  const fs::path out = dir / "paper";
  const auto r = cli_test::run({"reproduce", (dir / "coarse.toml").string(), "--out", out.string()}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"onset.csv", "onset.json", "scenario.toml", "README.md", "reproduce.json", "index.html",
                        "onset_acceleration.png", "onset_acceleration.svg", "onset_gamma.png", "onset_gamma.svg",
                        "plots/onset.gp", "run/series.csv", "run/frames.csv", "run/run.json", "run/scenario.toml",
                        "run/run_heights.png", "run/run_heights.svg", "run/snapshots.png", "run/snapshots.svg"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const char* f : {"onset_acceleration", "onset_gamma", "run/run_heights", "run/snapshots"}) {
    EXPECT_TRUE(figure_test::png_info(out / (std::string(f) + ".png")).valid) << f;
    EXPECT_EQ(figure_test::xml_problem(figure_test::slurp(out / (std::string(f) + ".svg"))), "") << f;
  }
  // The snapshots are the paper's Fig. 7 times.
  const std::string frames = figure_test::slurp(out / "run" / "frames.csv");
  for (const char* t : {"\n0,0,0,", "\n1,0.2,0,", "\n2,0.35,0,", "\n3,0.5,0,"}) EXPECT_NE(frames.find(t), std::string::npos) << t;

  const std::string html = figure_test::slurp(out / "index.html");
  // The onset table: every row of onset.csv (2 sizes x the amplitudes x 3 protocols), and the reading.
  const int points = cli_test::count_lines(cli_test::read_file(out / "onset.csv")) - 1;
  EXPECT_EQ(points % 6, 0);
  EXPECT_GE(points, 6 * 8);
  const auto table = html.find("<table class=\"onset\">");
  ASSERT_NE(table, std::string::npos);
  EXPECT_EQ(count(html.substr(table, html.find("</table>", table) - table), "<tr>"), 1 + points);
  for (const char* p : {"N = 2, ramp: Gamma_c", "N = 20, paper: Gamma_c", "N = 20, chirp: Gamma_c", "below Gamma = 1",
                        "abrupt start", "Renard", "run time", "Computed "})
    EXPECT_NE(html.find(p), std::string::npos) << p;
  // Every parameter with its unit.
  for (const char* p : {"<td><code>grains.young_pa</code></td><td>210000000000</td><td>Pa</td>",
                        "<td><code>contact.dissipation_s</code></td><td>3e-06</td><td>s</td>",
                        "<td><code>integrator.dt_s</code></td><td>4e-06</td><td>s</td>",
                        "<td><code>grains.density_kg_m3</code></td><td>7700</td><td>kg/m^3</td>",
                        "<td><code>run.frequency_hz</code></td><td>15</td><td>Hz</td>"})
    EXPECT_NE(html.find(p), std::string::npos) << p;
  // run/ keeps its own list, finished; `plot DIR` redraws it there (it was refused: "run/plots/run.gp: not
  // written by shakedem").
  EXPECT_NE(figure_test::slurp(out / "run" / ".shakedem-files").find("\nstate finished\n"), std::string::npos);
  const auto again = cli_test::run({"plot", out.string()}, dir.path());
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(figure_test::png_info(out / "run" / "snapshots.png").valid);
  expect_report_renders(out, dir.path(), 4);
}

}  // namespace
