// `blocksim run --animations` and `blocksim animate` end to end: the files written, the frame
// count of the video, the page of animate equal to the page of the run, --column changing only
// what it overrides, rerun. The bad input (and Ctrl-C during a render) is in the corpus,
// tests/bad/animate/ and tests/bad/animation/. Frames are small and few: the renders take well
// under a second each.

#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/run_diagram.h"
#include "tests/support/shell.h"

namespace fs = std::filesystem;

namespace {

tests::ShellResult blocksim(const std::string& args) {
  return tests::run_shell(std::string(BLOCKSIM_EXE) + " " + args);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blocksim_animate_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const char* const kExperiment = "exp_5_3_line_free_resize";

// A copy of E-5.3 in `dir` that declares one small animation instead of the experiment's own:
// 5 fps at half speed, 160x90.
fs::path experiment_copy(const fs::path& dir) {
  std::string xml = tests::read_file(
      tests::source_path(std::string("diagrams/cobot/") + kExperiment + ".xml"));
  for (auto a = xml.find("<animation "); a != std::string::npos; a = xml.find("<animation ")) {
    const auto line = xml.rfind('\n', a);
    const auto stop = xml.find("/>", a);
    REQUIRE(stop != std::string::npos);
    xml.erase(line == std::string::npos ? a : line, stop + 2 - (line == std::string::npos ? a : line));
  }
  const auto end = xml.rfind("</diagram>");
  REQUIRE(end != std::string::npos);
  xml.insert(end, "  <animation id=\"anim_5_3\" kind=\"cobot\" fps=\"5\" speed=\"0.5\" "
                  "size=\"160x90\" trail=\"0.4\"/>\n");
  const fs::path copy = dir / (std::string(kExperiment) + ".xml");
  std::ofstream(copy) << xml;
  return copy;
}

// The subsystem files of the copy are those of diagrams/cobot.
std::string includes() { return "--include-path " + tests::source_path("diagrams/cobot"); }

// The page's frames, as JSON text (html.h: <script type="application/json" id="blocksim-animation">).
std::string page_json(const fs::path& html) {
  const std::string page = tests::read_file(html);
  const std::string open = "id=\"blocksim-animation\">";
  const auto a = page.find(open);
  const auto b = page.find("</script>", a);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  return page.substr(a + open.size(), b - a - open.size());
}

// `json` split into the values of its "labels" keys and everything else.
struct Split {
  std::string rest;
  std::vector<std::string> labels;
};
Split split_labels(const std::string& json) {
  Split s;
  const std::string key = "\"labels\":";
  std::size_t i = 0;
  while (true) {
    const auto k = json.find(key, i);
    s.rest += json.substr(i, k == std::string::npos ? std::string::npos : k - i);
    if (k == std::string::npos) break;
    std::size_t j = k + key.size();
    int depth = 0;
    bool in_string = false;
    const std::size_t start = j;
    for (; j < json.size(); ++j) {  // the balanced [...] value, brackets inside strings skipped
      const char c = json[j];
      if (in_string) {
        if (c == '\\') ++j;
        else if (c == '"') in_string = false;
      } else if (c == '"') {
        in_string = true;
      } else if (c == '[') {
        ++depth;
      } else if (c == ']' && --depth == 0) {
        ++j;
        break;
      }
    }
    s.labels.push_back(json.substr(start, j - start));
    s.rest += key;
    i = j;
  }
  return s;
}

int video_frames(const fs::path& video) {
  const auto r = tests::run_shell("ffprobe -v error -count_frames -select_streams v:0 "
                                  "-show_entries stream=nb_read_frames -of csv=p=0 '" +
                                  video.string() + "'");
  REQUIRE_MESSAGE(r.status == 0, r.out);
  return std::stoi(r.out);
}

}  // namespace

TEST_CASE("run --animations: every declared animation as DIR/<run name>/<id>.mp4 and .html, "
          "the video of duration fps / speed + 1 frames") {
  const fs::path dir = fresh_dir("run");
  const fs::path xml = experiment_copy(dir);
  const auto r = blocksim("run " + xml.string() + " " + includes() + " --t-end 1 --out " +
                          (dir / "out").string() + " --animations " + (dir / "anim").string());
  REQUIRE_MESSAGE(r.status == 0, r.out);
  const fs::path anim = dir / "anim" / kExperiment;
  CHECK(r.out.find("wrote " + (anim / "anim_5_3.mp4").string() + "\n") != std::string::npos);
  CHECK(r.out.find("wrote " + (anim / "anim_5_3.html").string() + "\n") != std::string::npos);
  CHECK(fs::exists(anim / "three.min.js"));
  CHECK_FALSE(fs::exists(anim / "anim_5_3.gif"));  // default formats: mp4 and html
  // t = 0 .. 1 s at 5 frames per second of video, half speed: 1 * 5 / 0.5 + 1 frames, exact
  CHECK(video_frames(anim / "anim_5_3.mp4") == 11);
  // the run's own files are there as without --animations
  CHECK(fs::exists(dir / "out" / (std::string(kExperiment) + ".csv")));
  CHECK(fs::exists(dir / "out" / (std::string(kExperiment) + ".json")));
}

TEST_CASE("animate RUN.csv --from: the page run --animations wrote, without --from the "
          "defaults give the same frames, --column changes only what it overrides") {
  const fs::path dir = fresh_dir("animate");
  const fs::path xml = experiment_copy(dir);
  const std::string csv = (dir / "out" / (std::string(kExperiment) + ".csv")).string();
  REQUIRE(blocksim("run " + xml.string() + " " + includes() + " --t-end 1 --out " +
                   (dir / "out").string() + " --animations " + (dir / "anim").string() +
                   " --animation-format html,gif --quiet")
              .status == 0);
  const fs::path run_page = dir / "anim" / kExperiment / "anim_5_3.html";
  REQUIRE(fs::exists(run_page));
  CHECK(fs::exists(dir / "anim" / kExperiment / "anim_5_3.gif"));
  CHECK_FALSE(fs::exists(dir / "anim" / kExperiment / "anim_5_3.mp4"));

  // --from: the declared animation over the CSV: byte for byte the page of the run
  const fs::path from_page = dir / "from" / "page.html";
  const auto a = blocksim("animate " + csv + " --kind cobot --from " + xml.string() + " " +
                          includes() + " -o " + from_page.string());
  REQUIRE_MESSAGE(a.status == 0, a.out);
  CHECK(a.out == "wrote " + from_page.string() + "\n");
  CHECK(fs::exists(dir / "from" / "three.min.js"));
  CHECK(tests::read_file(from_page) == tests::read_file(run_page));

  // without --from: the defaults of a cobot animation (id "cobot") with the same values given
  // as options: the same frames
  const fs::path plain_page = dir / "plain" / "page.html";
  const auto p = blocksim("animate " + csv + " --kind cobot --fps 5 --speed 0.5 --size 160x90 "
                          "--trail 0.4 --quiet -o " + plain_page.string());
  REQUIRE_MESSAGE(p.status == 0, p.out);
  CHECK(p.out.empty());  // --quiet
  std::string plain = page_json(plain_page), declared = page_json(run_page);
  REQUIRE(plain.find("\"id\":\"cobot\"") != std::string::npos);
  REQUIRE(declared.find("\"id\":\"anim_5_3\"") != std::string::npos);
  plain.replace(plain.find("\"id\":\"cobot\""), 12, "\"id\":\"anim_5_3\"");
  CHECK(plain == declared);

  // --column s=U: the corner's s reads U (0.5 throughout) instead of the arc length; every
  // line and marker stays as it was
  const fs::path over_page = dir / "over" / "page.html";
  const auto c = blocksim("animate " + csv + " --kind cobot --from " + xml.string() + " " +
                          includes() + " --column s=U --quiet -o " + over_page.string());
  REQUIRE_MESSAGE(c.status == 0, c.out);
  const Split base = split_labels(declared), over = split_labels(page_json(over_page));
  CHECK(over.rest == base.rest);
  REQUIRE(over.labels.size() == base.labels.size());
  REQUIRE(base.labels.size() == 11);
  int differ = 0;
  for (std::size_t k = 0; k < base.labels.size(); ++k) differ += over.labels[k] != base.labels[k];
  CHECK(differ == 10);  // s = U t = 0.5 t differs from U = 0.5 at every frame but t = 1 s
  CHECK(over.labels.back() == base.labels.back());
}

TEST_CASE("rerun of a run with --animations: into the recorded folder, or --out DIR/animations, "
          "or --animations DIR") {
  const fs::path dir = fresh_dir("rerun");
  const std::string valid = tests::source_path("tests/bad/animation/valid.xml");
  REQUIRE(blocksim("run " + valid + " --out " + (dir / "out").string() + " --animations " +
                   (dir / "anim").string() + " --animation-format html --quiet")
              .status == 0);
  REQUIRE(fs::exists(dir / "anim" / "valid" / "robot.html"));
  fs::remove_all(dir / "anim");
  const std::string record = (dir / "out" / "valid.json").string();

  auto r = blocksim("rerun " + record + " --quiet");
  REQUIRE_MESSAGE(r.status == 0, r.out);
  CHECK(fs::exists(dir / "anim" / "valid" / "robot.html"));  // the recorded folder

  r = blocksim("rerun " + record + " --out " + (dir / "again").string() + " --quiet");
  REQUIRE_MESSAGE(r.status == 0, r.out);
  CHECK(fs::exists(dir / "again" / "animations" / "valid" / "robot.html"));

  r = blocksim("rerun " + record + " --animations " + (dir / "elsewhere").string() +
               " --animation-format gif --quiet");
  REQUIRE_MESSAGE(r.status == 0, r.out);
  CHECK(fs::exists(dir / "elsewhere" / "valid" / "robot.gif"));
  CHECK_FALSE(fs::exists(dir / "elsewhere" / "valid" / "robot.html"));
}

TEST_CASE("animate --kind arm --from: the DH table of the diagram's DhChain, a perspective view") {
  const fs::path dir = fresh_dir("arm");
  const std::string xml = tests::source_path("diagrams/arm/exp_2_6_joint_quintic.xml");
  REQUIRE(blocksim("run " + xml + " --t-end 0.5 --out " + dir.string() + " --quiet").status == 0);
  const fs::path page = dir / "arm.html";
  const auto r = blocksim("animate " + (dir / "exp_2_6_joint_quintic.csv").string() +
                          " --kind arm --from " + xml + " --fps 4 --size 160x90 --quiet -o " +
                          page.string());
  REQUIRE_MESSAGE(r.status == 0, r.out);
  const std::string json = page_json(page);
  CHECK(json.find("\"kind\":\"arm\"") != std::string::npos);
  CHECK(json.find("\"perspective\"") != std::string::npos);
}
