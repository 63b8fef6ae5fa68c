// base/escape.hpp, the one escaping module (issue 33, class 3): every output
// format keeps a hostile string (newlines, control characters, DEL, C1, U+2028,
// bidirectional overrides, broken UTF-8) on its line and inside its quotes, and
// the formats that can carry any text read back as that text.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "shakedem/base/error.hpp"
#include "shakedem/base/escape.hpp"

namespace {

namespace esc = shakedem::escape;

// Every byte 0..255, U+0085, U+2028, U+2029, U+202E, U+FEFF, a broken sequence.
const std::string kHostile = [] {
  std::string s = "x\nshell touch PWNED\n#.toml \r\t\x1b[31m\x7f&\"'$`@#\\ ";
  for (int c = 0; c < 256; ++c) s += static_cast<char>(c);
  return s + "\xc2\x85|\xe2\x80\xa8|\xe2\x80\xa9|\xe2\x80\xae|\xef\xbb\xbf|\xe2\x80|\xc0\xaf|\xed\xa0\x80|end &";
}();

bool has_control(const std::string& s) {
  for (unsigned char c : s)
    if (c < 0x20 || c == 0x7f) return true;
  return false;
}

// No raw C1, line/paragraph separator or bidirectional override either.
bool has_invisible(const std::string& s) {
  for (const char* seq : {"\xc2\x85", "\xe2\x80\xa8", "\xe2\x80\xa9", "\xe2\x80\xae", "\xef\xbb\xbf"})
    if (s.find(seq) != std::string::npos) return true;
  return false;
}

TEST(UnitEscape, MessageShowsEveryControlAsAVisibleEscape) {
  EXPECT_EQ(esc::message("a\nb"), "a\\x0ab");
  EXPECT_EQ(esc::message("\x7f\x01"), "\\x7f\\x01");
  EXPECT_EQ(esc::message("\xc2\x85"), "\\u0085");            // NEL, a C1 control
  EXPECT_EQ(esc::message("a\xe2\x80\xa8" "b"), "a\\u2028b");  // LINE SEPARATOR
  EXPECT_EQ(esc::message("\xe2\x80\xae"), "\\u202e");          // RIGHT-TO-LEFT OVERRIDE
  EXPECT_EQ(esc::message("\xff\xc3"), "\\xff\\xc3");           // not UTF-8
  EXPECT_EQ(esc::message("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate
  EXPECT_EQ(esc::message("Pöschel Γ ω²"), "Pöschel Γ ω²");     // printable UTF-8 as it is
  EXPECT_EQ(esc::message("C:\\dir"), "C:\\dir");               // a backslash as it is
  const std::string m = esc::message(kHostile);
  EXPECT_FALSE(has_control(m));
  EXPECT_FALSE(has_invisible(m));
  EXPECT_EQ(esc::message(m), m) << "escaping twice changes nothing";
}

TEST(UnitEscape, MessageCutsAtACodePoint) {
  EXPECT_EQ(esc::message(std::string(300, 'a'), 200), std::string(200, 'a') + "...");
  EXPECT_EQ(esc::message("aé", 2), "a...");  // é is two bytes: not split
  EXPECT_EQ(shakedem::escaped(std::string(201, '\n')).size(), 200 * 4 + 3);
  EXPECT_EQ(shakedem::escaped("\x01\x02\xff"), "\\x01\\x02\\xff");
}

TEST(UnitEscape, PathOfAMessage) {
  EXPECT_EQ(esc::path(std::filesystem::path("x\nshell touch PWNED\n#.toml")), "x\\x0ashell touch PWNED\\x0a#.toml");
}

TEST(UnitEscape, LammpsCommentStaysOnItsLineAndIsNotContinued) {
  const std::string c = esc::lammps_comment(kHostile);
  EXPECT_FALSE(has_control(c));
  EXPECT_FALSE(has_invisible(c));
  EXPECT_EQ(c.find('&'), std::string::npos) << "a trailing & joins the next line";
  EXPECT_EQ(c.find('"'), std::string::npos) << "triple quotes join lines";
  EXPECT_EQ(esc::lammps_comment("x\nshell touch PWNED\n#.toml"), "x\\x0ashell touch PWNED\\x0a#.toml");
  const std::string s = esc::lammps_string(kHostile);
  ASSERT_GE(s.size(), 2u);
  EXPECT_EQ(s.front(), '"');
  EXPECT_EQ(s.back(), '"');
  const std::string inner = s.substr(1, s.size() - 2);
  EXPECT_EQ(inner.find_first_of("\"'$&#"), std::string::npos) << inner;
  EXPECT_FALSE(has_control(inner));
}

TEST(UnitEscape, TomlStringReadsBackAsItself) {
  // Well-formed UTF-8 reads back byte for byte.
  std::string text = "x\nshell touch PWNED\n#.toml \r\t\"\\ \x7f\x01\x1f";
  text += "\xc2\x85|\xe2\x80\xa8|\xe2\x80\xae|é";
  const std::string doc = "key = " + esc::toml_string(text) + "\n";
  EXPECT_EQ(std::count(doc.begin(), doc.end(), '\n'), 1) << doc;
  EXPECT_FALSE(has_invisible(doc));
  const toml::table t = toml::parse(doc);
  EXPECT_EQ(t["key"].value<std::string>().value_or("?"), text);
  // Broken UTF-8 cannot be in a TOML file: shown as text, and the file still parses.
  const toml::table b = toml::parse("key = " + esc::toml_string(kHostile) + "\n");
  EXPECT_TRUE(b["key"].is_string());
  // A comment is one line without a control character.
  const std::string comment = esc::toml_comment(kHostile);
  EXPECT_FALSE(has_control(comment));
  EXPECT_NO_THROW(toml::parse("# source: " + comment + "\nkey = 1\n"));
}

TEST(UnitEscape, CsvFieldIsOneFieldOnOneLine) {
  EXPECT_EQ(esc::csv_field("ramp"), "ramp");
  EXPECT_EQ(esc::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(esc::csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(esc::csv_field("a\nb"), "a\\x0ab");
  EXPECT_EQ(esc::csv_field("note", true), "\"note\"");
  const std::string f = esc::csv_field(kHostile);
  EXPECT_FALSE(has_control(f));
  // Inside the quotes, every quote is doubled.
  const std::string inner = f.substr(1, f.size() - 2);
  for (std::size_t k = 0; k < inner.size(); ++k)
    if (inner[k] == '"') {
      ASSERT_EQ(inner[++k], '"') << inner;
    }
}

TEST(UnitEscape, HtmlHasNoMarkupAndNoControls) {
  EXPECT_EQ(esc::html("<script>alert('x')</script> & \"q\""),
            "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;q&quot;");
  EXPECT_EQ(esc::html("line 1\nline 2\tend"), "line 1\nline 2\tend");  // a <pre> keeps its lines
  const std::string h = esc::html(kHostile);
  EXPECT_EQ(h.find_first_of("<>\"'"), std::string::npos);
  for (unsigned char c : h) EXPECT_TRUE(c >= 0x20 || c == '\n' || c == '\t') << int(c);
  EXPECT_FALSE(has_invisible(h));
}

TEST(UnitEscape, GnuplotStringHasNoSubstitutionAndReadsBackAsItself) {
  const std::string text = "x\nshell `touch PWNED` @m $d \"q\" 'a' \\ \x7f\x01 é";
  const std::string g = esc::gnuplot_string(text);
  EXPECT_FALSE(has_control(g));
  EXPECT_EQ(g.substr(1, g.size() - 2).find_first_of("`@$\"'"), std::string::npos) << g;
  // gnuplot, if installed, prints it back as the same bytes.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "shakedem_escape_gnuplot";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path script = dir / "t.gp", out = dir / "out.txt";
  std::ofstream(script, std::ios::binary) << "set print '" << out.string() << "'\nprint " << g << "\n";
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot t.gp 2>/dev/null";
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out, std::ios::binary);
  const std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(back, text + "\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "PWNED"));
}

}  // namespace
