// Figures, report and ParaView output as a user gets them from the program:
// `run` draws the time series and the snapshots, writes frames.csv, run.json,
// index.html and (--vtk) a .pvd series; `plot` redraws the onset figures of a
// sweep folder and overlays measured points; bad input exits 2 before
// anything is written; a missing gnuplot exits 4 and keeps the tables.
#include <cmath>
#include <algorithm>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"
#include "figure_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::ScratchDir;

// Every PNG and SVG of `names` in `dir`: a PNG signature and a sensible size,
// SVG well-formed XML.
void expect_figures(const fs::path& dir, const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    SCOPED_TRACE(n);
    const auto png = figure_test::png_info(dir / (n + ".png"));
    EXPECT_TRUE(png.valid);
    EXPECT_GE(png.width, 600u);
    EXPECT_LE(png.width, 4000u);
    EXPECT_GE(png.height, 300u);
    EXPECT_LE(png.height, 4000u);
    EXPECT_GT(fs::file_size(dir / (n + ".png")), 10000u);  // not a blank canvas
    const std::string svg = figure_test::slurp(dir / (n + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_EQ(figure_test::xml_problem(svg), "");
    EXPECT_EQ(figure_test::xmllint_problem(dir / (n + ".svg")), "");
    EXPECT_FALSE(fs::exists(dir / (n + ".png.tmp")));
    EXPECT_FALSE(fs::exists(dir / (n + ".svg.tmp")));
  }
}

// Every local link of DIR/index.html resolves; no remote reference.
void expect_links_resolve(const fs::path& dir, int min_links) {
  const std::string html = figure_test::slurp(dir / "index.html");
  const auto links = figure_test::local_links(html);
  EXPECT_GE(static_cast<int>(links.size()), min_links);
  for (const std::string& l : links) EXPECT_TRUE(fs::exists(dir / l)) << "broken link " << l;
  EXPECT_TRUE(figure_test::remote_references(html).empty());
}

std::vector<std::string> run_args(const fs::path& out) {
  return {"run",         "--balls",     "3",     "--amplitude", "2e-3", "--frequency",    "15",
          "--duration",  "0.06",        "--protocol", "paper",  "--snapshots", "0,0.03,0.06", "--vtk",
          "--vtk-interval", "0.01",     "--out", out.string()};
}

TEST(CliFigures, RunDrawsItsFiguresAndWritesTheParaViewSeries) {
  ScratchDir dir;
  const fs::path out = dir / "run";
  const auto r = cli_test::run(run_args(out), dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 snapshots to"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("7 ParaView frames to"), std::string::npos) << r.out;
  expect_figures(out, {"run_heights", "snapshots"});
  for (const char* script : {"plots/run.gp", "plots/snapshots.gp"}) EXPECT_TRUE(fs::exists(out / script));

  // frames.csv: 3 frames x 3 grains, at the asked times.
  const auto rows = cli_test::lines_of(cli_test::read_file(out / "frames.csv"));
  ASSERT_EQ(rows.size(), 1u + 9u);
  EXPECT_EQ(rows[0], "frame,time_s,id,x_m,y_m,radius_m,vx_m_s,vy_m_s,omega_rad_s,fx_n,fy_n,contacts,plate_y_m");
  EXPECT_EQ(rows[1].rfind("0,0,0,", 0), 0u);
  EXPECT_EQ(rows[4].rfind("1,0.03,0,", 0), 0u);
  EXPECT_EQ(rows[9].rfind("2,0.06,2,", 0), 0u);

  // run.json: what the figures and the report are labelled with.
  const cli_test::Json j = cli_test::JsonParser(cli_test::read_file(out / "run.json")).parse();
  EXPECT_EQ(j["balls"].number(), 3);
  EXPECT_EQ(j["frequency_hz"].number(), 15);
  EXPECT_EQ(j["protocol"].string(), "paper");
  EXPECT_TRUE(j["separated"].boolean());
  EXPECT_GT(j["separation_time_s"].number(), 0);
  EXPECT_NEAR(j["gamma"].number(), 2e-3 * std::pow(2 * M_PI * 15, 2) / 9.81, 1e-12);
  EXPECT_EQ(j["snapshot_frames"].number(), 3);
  EXPECT_EQ(j["vtk_frames"].number(), 7);

  // The .pvd: every frame of both parts, in increasing time, each file present.
  const std::string pvd = figure_test::slurp(out / "column.pvd");
  EXPECT_EQ(figure_test::xml_problem(pvd), "");
  std::vector<double> times[2];
  for (std::size_t k = pvd.find("<DataSet "); k != std::string::npos; k = pvd.find("<DataSet ", k + 1)) {
    const std::string entry = pvd.substr(k, pvd.find("/>", k) - k);
    const int part = std::stoi(figure_test::attribute(entry, "part"));
    ASSERT_TRUE(part == 0 || part == 1) << entry;
    times[part].push_back(std::stod(figure_test::attribute(entry, "timestep")));
    const fs::path file = out / figure_test::attribute(entry, "file");
    ASSERT_TRUE(fs::exists(file)) << file;
    const std::string vtp = figure_test::slurp(file);
    // Binary (appended raw data after the markup): the markup is well-formed XML.
    const std::size_t appended = vtp.find("  <AppendedData encoding=\"raw\">\n   _");
    ASSERT_NE(appended, std::string::npos) << file;
    EXPECT_EQ(figure_test::xml_problem(vtp.substr(0, appended) + "</VTKFile>\n"), "") << file;
    EXPECT_TRUE(vtp.ends_with("\n  </AppendedData>\n</VTKFile>\n")) << file;
    if (part == 0) {
      EXPECT_NE(vtp.find("NumberOfPoints=\"3\""), std::string::npos) << file;
      for (const char* a : {"radius", "velocity", "angular_velocity", "id", "contact_force"})
        EXPECT_NE(vtp.find(std::string("Name=\"") + a + "\""), std::string::npos) << a << " in " << file;
    } else {
      EXPECT_NE(vtp.find("NumberOfLines=\"3\""), std::string::npos) << file;  // plate and two tube walls
    }
  }
  for (const auto& t : times) {
    ASSERT_EQ(t.size(), 7u);
    for (std::size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(t[k], 0.01 * static_cast<double>(k), 1e-12);
    EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
  }

  // The report: the figures, the run's parameters with units, version; links resolve.
  const std::string html = figure_test::slurp(out / "index.html");
  EXPECT_NE(html.find("<img src=\"run_heights.png\""), std::string::npos);
  EXPECT_NE(html.find("<img src=\"snapshots.png\""), std::string::npos);
  // The version the program reports: "0.1.0 (git describe)".
  const std::string version = cli_test::run({"--version"}, dir.path()).out;
  const std::string describe = version.substr(version.find('(') + 1, version.find(')') - version.find('(') - 1);
  EXPECT_NE(html.find("(git " + describe + ")"), std::string::npos) << describe;
  EXPECT_NE(html.find("<td><code>grains.radius_m</code></td><td>0.0125</td><td>m</td>"), std::string::npos);
  EXPECT_NE(html.find("<td><code>run.frequency_hz</code></td><td>15</td><td>Hz</td>"), std::string::npos);
  EXPECT_NE(html.find("column.pvd"), std::string::npos);
  expect_links_resolve(out, 8);
}

TEST(CliFigures, PlotRedrawsTheOnsetFiguresAndOverlaysMeasuredPoints) {
  ScratchDir dir;
  const fs::path out = dir / "sweep";
  auto r = cli_test::run({"sweep", "--balls", "1,2", "--amplitudes", "3e-3", "--protocols", "ramp,paper", "--tolerance",
                          "1", "--out", out.string()},
                         dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  // Made-up points, for the test only (not measurements).
  cli_test::write_file(dir / "measured.csv",
                       "# invented for a test\nballs,frequency_hz,critical_acceleration_m_s2,uncertainty_m_s2\n"
                       "2,9,9.2,0.3\n2,12,8.9,\n");
  r = cli_test::run({"plot", out.string(), "--experiment", (dir / "measured.csv").string()}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_figures(out, {"onset_acceleration", "onset_gamma"});
  EXPECT_TRUE(fs::exists(out / "experiment.csv"));
  const std::string svg = figure_test::slurp(out / "onset_gamma.svg");
  // The key names each size, protocol and the measured points once.
  for (const char* title : {"measured", "N = 1", "N = 2", "ramp", "paper"})
    EXPECT_NE(svg.find(std::string("<title>") + title + "</title>"), std::string::npos) << title;
  std::string html = figure_test::slurp(out / "index.html");
  EXPECT_NE(html.find("Measured points (2 points for N = 2"), std::string::npos);
  EXPECT_NE(html.find("below Gamma = 1"), std::string::npos);
  // Varied over the table, not the placeholder of the fingerprint.
  EXPECT_NE(html.find("<td><code>grains.count</code></td><td>1, 2</td>"), std::string::npos);
  expect_links_resolve(out, 6);

  // Drawn again without --experiment: the folder's experiment.csv is used.
  fs::remove(out / "onset_gamma.svg");
  r = cli_test::run({"plot", out.string()}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(figure_test::slurp(out / "onset_gamma.svg").find("<title>measured</title>"), std::string::npos);

  // A bad file: exit 2, one line naming file, line and column; nothing redrawn.
  cli_test::write_file(dir / "bad.csv", "balls,frequency_hz,critical_acceleration_m_s2\n2,9,9.2\n2,x,9\n");
  html = figure_test::slurp(out / "index.html");
  r = cli_test::run({"plot", out.string(), "--experiment", (dir / "bad.csv").string()}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(cli_test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find((dir / "bad.csv").string() + ":3: column 2 (frequency_hz) = \"x\""), std::string::npos)
      << r.err;
  EXPECT_EQ(figure_test::slurp(out / "index.html"), html);
}

TEST(CliFigures, BadInputExitsTwoBeforeWriting) {
  ScratchDir dir;
  cli_test::write_file(dir / "bad.csv", "balls,frequency_hz\n2,9\n");
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  const std::string out = (dir / "out").string();
  for (const Case& c : std::vector<Case>{
           {{"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "10", "--duration", "0.1", "--snapshots",
             "0,0.2", "--out", out},
            "--snapshots = 0.2 s"},
           {{"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "10", "--duration", "0.1", "--snapshots",
             "-0.01", "--out", out},
            "--snapshots = -0.01 s"},
           {{"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "10", "--duration", "0.1", "--vtk",
             "--vtk-interval", "0", "--out", out},
            "--vtk-interval = 0 s"},
           {{"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "10", "--duration", "0.1", "--vtk",
             "--vtk-interval", "1e-7", "--out", out},
            "--vtk-interval = 1e-07 s"},
           {{"reproduce", "--experiment", (dir / "bad.csv").string(), "--out", out}, "frequency_hz"},
           {{"reproduce", "--experiment", (dir / "missing.csv").string(), "--out", out}, "missing.csv"},
           {{"plot", (dir / "nothing").string()}, "not a folder"},
           {{"plot", dir.path().string()}, "nothing to draw"},
       }) {
    SCOPED_TRACE(c.args[0] + " " + c.names);
    const auto r = cli_test::run(c.args, dir.path());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(cli_test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST(CliFigures, MissingGnuplotExitsFourAndKeepsTheTables) {
  ScratchDir dir;
  ::setenv("SHAKEDEM_GNUPLOT", "/nonexistent/gnuplot", 1);
  const auto r = cli_test::run({"run", "--balls", "1", "--amplitude", "1e-3", "--frequency", "10", "--duration",
                                "0.01", "--out", (dir / "out").string()},
                               dir.path());
  ::unsetenv("SHAKEDEM_GNUPLOT");
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("gnuplot (/nonexistent/gnuplot) not found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("shakedem plot"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "series.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "run.json"));
  // With gnuplot back, `plot` draws what `run` could not.
  const auto p = cli_test::run({"plot", (dir / "out").string()}, dir.path());
  EXPECT_EQ(p.code, 0) << p.err;
  expect_figures(dir / "out", {"run_heights"});
}

TEST(CliFigures, NoFiguresStillWritesTheReport) {
  ScratchDir dir;
  const auto r = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "10", "--duration",
                                "0.01", "--no-figures", "--out", (dir / "out").string()},
                               dir.path());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "run_heights.png"));
  EXPECT_NE(figure_test::slurp(dir / "out" / "index.html").find("The figures were not drawn"), std::string::npos);
  expect_links_resolve(dir / "out", 3);
}

}  // namespace
