// `shakedem states` on a 3D layer: each point's surface (docs/model.md section
// 18.7) in its folder, the height field and the spectrum its pattern verdict
// judged (io/surface_csv.hpp), its picture states_pattern.{png,svg} beside its
// row in index.html, redrawn by `plot DIR`; a 2D bed's point writes none.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cli_test_support.hpp"
#include "figure_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::read_file;
using cli_test::ScratchDir;

// examples/layer_3d.toml made small: `grains` spheres of d = 2-2.2 mm, the box `width`
// wide, `dimension`, written to DIR/layer.toml.
fs::path small_layer(const ScratchDir& dir, int dimension, int grains, const std::string& width) {
  std::string toml;
  for (const std::string& line : cli_test::lines_of(read_file(fs::path(SHAKEDEM_SOURCE_DIR) / "examples/layer_3d.toml")))
    toml += (line.starts_with("grains = ")      ? "grains = " + std::to_string(grains)
             : line.starts_with("width_m = ")   ? "width_m = " + width
             : line.starts_with("dimension = ") ? "dimension = " + std::to_string(dimension)
                                                : line) +
            "\n";
  cli_test::write_file(dir / "layer.toml", toml);
  return dir / "layer.toml";
}

cli_test::Result states(const ScratchDir& dir, const fs::path& toml, const fs::path& out,
                        const std::vector<std::string>& more = {}) {
  std::vector<std::string> args{"states", toml.string(), "--gamma", "3", "--frequency", "15", "--ramp-periods", "1",
                                "--transient-periods", "1", "--observe-periods", "8", "--jobs", "1",
                                "--cache-dir", (dir / "cache").string(), "--out", out.string()};
  args.insert(args.end(), more.begin(), more.end());
  return cli_test::run(args, dir.path());
}

// A table's rows after its comment lines and its header (which must be `header`), split.
std::vector<std::vector<std::string>> rows_of(const fs::path& csv, const std::string& header, std::string* comments) {
  std::vector<std::vector<std::string>> rows;
  bool seen = false;
  for (const std::string& line : cli_test::lines_of(read_file(csv))) {
    if (!seen && line.starts_with("#")) {
      *comments += line + "\n";
      continue;
    }
    if (!seen) {
      EXPECT_EQ(line, header) << csv;
      seen = true;
      continue;
    }
    rows.push_back(cli_test::split(line, ','));
  }
  EXPECT_TRUE(seen) << csv;
  return rows;
}

bool whole_png(const fs::path& p) {
  const std::string b = read_file(p);
  return b.starts_with("\x89PNG") && b.ends_with(std::string("IEND\xae\x42\x60\x82", 8)) && figure_test::png_info(p).valid;
}

bool whole_svg(const fs::path& p) {
  const std::string s = read_file(p);
  const std::size_t end = s.rfind("</svg>");
  return end != std::string::npos && s.find_first_not_of(" \t\r\n", end + 6) == std::string::npos &&
         figure_test::xml_problem(s).empty();
}

// 200 spheres in a box of 17 mm (its grid: 8 cells of 2.1 mm a side, 3 layers), Gamma 3 at
// 15 Hz, 1 + 1 + 8 periods: about 4 s with the settling. The tables alone
// (--no-figures), then `plot DIR` draws the picture from them.
TEST(CliStatesPattern, A3DPointGetsItsSurfaceAndItsPicture) {
  ScratchDir dir;
  const fs::path toml = small_layer(dir, 3, 200, "0.017"), out = dir / "layer";
  const auto r = states(dir, toml, out, {"--no-figures"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string point = "fields/gamma_3_grains_200_f_15";
  const fs::path folder = out / point;
  const fs::path png = folder / "states_pattern.png", svg = folder / "states_pattern.svg";
  EXPECT_FALSE(fs::exists(png));

  // The height field: one row per cell, x fastest, the cells' centres inside the box;
  // h less its mean over the cells (sums to 0).
  std::string comments;
  const auto height = rows_of(folder / "surface_height.csv", "x_m,y_m,h_m,pattern_m", &comments);
  ASSERT_EQ(height.size(), 64u);
  double sum = 0, largest = 0;
  for (std::size_t k = 0; k < height.size(); ++k) {
    ASSERT_EQ(height[k].size(), 4u);
    for (const std::string& v : height[k]) EXPECT_TRUE(std::isfinite(std::stod(v))) << k;
    EXPECT_NEAR(std::stod(height[k][0]), (static_cast<double>(k % 8) + 0.5) * 2.1e-3, 1e-12) << k;
    EXPECT_NEAR(std::stod(height[k][1]), (static_cast<double>(k / 8) + 0.5) * 2.1e-3, 1e-12) << k;
    sum += std::stod(height[k][2]);
    largest = std::max(largest, std::abs(std::stod(height[k][2])));
  }
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(largest, 0.01);  // under the layer's own height
  EXPECT_NEAR(sum, 0.0, 1e-12);
  EXPECT_NE(comments.find("8 x 8 cells of 0.0021 m"), std::string::npos) << comments;
  EXPECT_NE(comments.find("of the last observed period"), std::string::npos) << comments;
  EXPECT_NE(comments.find("# verdict: "), std::string::npos) << comments;

  // The spectrum: one row per bin, q from -3 to 4 cycles across the box, power >= 0.
  comments.clear();
  const auto spectrum = rows_of(folder / "surface_spectrum.csv", "qx_cycles,qy_cycles,power_m2", &comments);
  ASSERT_EQ(spectrum.size(), 64u);
  for (std::size_t k = 0; k < spectrum.size(); ++k) {
    ASSERT_EQ(spectrum[k].size(), 3u);
    EXPECT_EQ(std::stoi(spectrum[k][0]), static_cast<int>(k % 8) - 3) << k;
    EXPECT_EQ(std::stoi(spectrum[k][1]), static_cast<int>(k / 8) - 3) << k;
    const double s = std::stod(spectrum[k][2]);
    EXPECT_TRUE(std::isfinite(s) && s >= 0) << k;
  }
  EXPECT_NE(comments.find("cycles across the grid of 0.0168 m"), std::string::npos) << comments;

  // `plot DIR` draws the picture, whole, listed in the folder's list with its tables,
  // beside the point's row in index.html.
  const auto p = cli_test::run({"plot", out.string()}, dir.path());
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_TRUE(whole_png(png));
  EXPECT_TRUE(whole_svg(svg));
  EXPECT_NE(p.out.find(point + "/states_pattern.svg"), std::string::npos) << p.out;
  const std::string listed = read_file(out / ".shakedem-files");
  for (const char* name : {"surface_height.csv", "surface_spectrum.csv", "states_pattern.png", "states_pattern.svg"})
    EXPECT_NE(listed.find("file " + point + "/" + name + "\n"), std::string::npos) << name << "\n" << listed;
  const std::string index = read_file(out / "index.html");
  EXPECT_NE(index.find("<img src=\"" + point + "/states_pattern.png\""), std::string::npos) << index;
  EXPECT_NE(index.find("<a href=\"" + point + "/surface_spectrum.csv\">"), std::string::npos);
  for (const std::string& link : figure_test::local_links(index)) EXPECT_TRUE(fs::exists(out / link)) << link;
  EXPECT_EQ(cli_test::temporary_files(out), 0);
  // --style paper: one journal column, 1016 px wide.
  const auto paper = cli_test::run({"plot", out.string(), "--style", "paper"}, dir.path());
  ASSERT_EQ(paper.code, 0) << paper.err;
  EXPECT_EQ(figure_test::png_info(png).width, 1016u);
  EXPECT_TRUE(whole_svg(svg));
}

TEST(CliStatesPattern, A2DPointWritesNone) {
  ScratchDir dir;
  const fs::path out = dir / "flat";
  const auto r = states(dir, small_layer(dir, 2, 40, "0.021"), out);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "fields" / "gamma_3_grains_40_f_15.vti"));
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_FALSE(name.starts_with("surface_") || name.starts_with("states_pattern")) << e.path();
  }
  EXPECT_EQ(read_file(out / "index.html").find("states_pattern"), std::string::npos);
}

}  // namespace
