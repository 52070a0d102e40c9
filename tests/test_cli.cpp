// The `softao` command as scripts see it: flags, errors, exit codes, files, stats JSON.
// Runs the built binary (SOFTAO_CLI_PATH) with small images.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "softao/image.hpp"
#include "test_util.hpp"

namespace {

using softao::test::file_exists;
using softao::test::temp_path;

using softao::test::is_one_error_line;
using softao::test::read_text;
using Run = softao::test::CommandRun;

Run softao_cli(const std::string& args) {
  return softao::test::run_command(SOFTAO_CLI_PATH, args, "cli");
}

// A fresh path (any old file removed) in the scratch folder.
std::string fresh(const std::string& name) {
  const std::string path = temp_path(name);
  std::filesystem::remove(path);
  return path;
}

bool has_key(const std::string& json, const std::string& key) {
  return json.find("\"" + key + "\":") != std::string::npos;
}

// The text after "key": up to the next ',' or '}' at the same level (flat values only).
std::string json_value(const std::string& json, const std::string& key) {
  const std::string needle = "\"" + key + "\":";
  const std::size_t at = json.find(needle);
  if (at == std::string::npos) return {};
  std::size_t start = at + needle.size();
  while (start < json.size() && json[start] == ' ') ++start;
  std::size_t end = start;
  if (json[start] == '[') {
    end = json.find(']', start) + 1;
  } else if (json[start] == '"') {
    end = json.find('"', start + 1) + 1;
  } else {
    end = json.find_first_of(",}\n", start);
  }
  return json.substr(start, end - start);
}

std::size_t frame_count(const std::string& json) {
  const std::string list = json_value(json, "frames");
  if (list.size() < 2 || list == "[]") return 0;
  std::size_t count = 1;
  for (const char c : list) count += c == ',' ? 1 : 0;
  return count;
}

// A one-triangle glTF (facing +Z) with a named camera node at z = 3.
std::string write_camera_gltf() {
  const std::string path = temp_path("cli_camera.gltf");
  std::ofstream file(path);
  file << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
"nodes":[{"mesh":0},{"camera":0,"name":"front","translation":[0,0,3]}],
"cameras":[{"type":"perspective","perspective":{"yfov":0.8,"znear":0.1,"zfar":10}}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[-1,-1,0],"max":[1,1,0]}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AACAvwAAgL8AAAAAAACAPwAAgL8AAAAAAAAAAAAAgD8AAAAA"}]})";
  return path;
}

const char* kSmall = "--size 64x48 --threads 2";

const std::vector<std::string> kContractKeys = {"width",
                                                "height",
                                                "threads",
                                                "simd",
                                                "triangles_in",
                                                "triangles_rasterized",
                                                "triangles_dropped",
                                                "raster_ms",
                                                "ao_ms",
                                                "blur_ms",
                                                "shade_ms",
                                                "frame_ms",
                                                "frame_min_ms",
                                                "prepare_ms",
                                                "frames",
                                                "camera"};

}  // namespace

TEST_CASE("--version and --help", "[cli]") {
  const Run version = softao_cli("--version");
  CHECK(version.exit_code == 0);
  CHECK(version.out.rfind("softao ", 0) == 0);
  CHECK(version.out.find('.') != std::string::npos);

  const Run help = softao_cli("--help");
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("render") != std::string::npos);

  const Run render_help = softao_cli("render --help");
  CHECK(render_help.exit_code == 0);
  for (const char* flag :
       {"--size",       "--eye",          "--target",      "--up",          "--camera",
        "--fov",        "--near",         "--far",         "--ao",          "--radius",
        "--directions", "--steps",        "--angle-bias",  "--attenuation", "--contrast",
        "--samples",    "--blur",         "--blur-radius", "--threads",     "--simd",
        "--repeat",     "-o, --out",      "--ao-out",      "--depth-out",   "--normal-out",
        "--stats-json", "--list-builtins"}) {
    INFO(flag);
    CHECK(render_help.out.find(flag) != std::string::npos);
  }
  CHECK(render_help.out.find("[default: 1920x1080]") != std::string::npos);
  CHECK(render_help.out.find("[default: hbao]") != std::string::npos);
}

TEST_CASE("--list-builtins names the builtin scenes", "[cli]") {
  const Run run = softao_cli("render --list-builtins");
  CHECK(run.exit_code == 0);
  CHECK(run.out.find("builtin:default") != std::string::npos);
}

TEST_CASE("usage errors: no command, unknown command, unavailable commands", "[cli]") {
  const Run none = softao_cli("");
  CHECK(none.exit_code == 2);
  CHECK(is_one_error_line(none.err));

  const Run unknown = softao_cli("frobnicate");
  CHECK(unknown.exit_code == 2);
  CHECK(is_one_error_line(unknown.err));
  CHECK(unknown.err.find("frobnicate") != std::string::npos);

  // Subcommands not in this build say so in one line and exit 2.
  for (const char* command : {"compare", "sweep", "bake", "view"}) {
    const Run run = softao_cli(std::string(command) + " --help");
    if (run.err.find("not available in this build") == std::string::npos) continue;
    INFO(command);
    CHECK(run.exit_code == 2);
    CHECK(is_one_error_line(run.err));
    CHECK(run.err.find(command) != std::string::npos);
  }
}

TEST_CASE("every contract flag is accepted and every output written", "[cli]") {
  const std::string shaded = fresh("cli_all.ppm");
  const std::string ao = fresh("cli_all_ao.pfm");
  const std::string depth = fresh("cli_all_depth.pfm");
  const std::string normals = fresh("cli_all_normals.pfm");
  const std::string stats = fresh("cli_all.json");
  const Run run = softao_cli(
      "render builtin:default --size 64x48 --eye 3,2,4 --target 0,0,0 --up 0,1,0 --fov 50 "
      "--near 0.1 --far 50 --ao hbao --radius 0.1 --directions 4 --steps 3 --angle-bias 0.3 "
      "--attenuation 0.9 --contrast 1.1 --samples 8 --blur gaussian --blur-radius 2 --threads 2 "
      "--simd scalar --repeat 2 -o " +
      shaded + " --ao-out " + ao + " --depth-out " + depth + " --normal-out " + normals +
      " --stats-json " + stats);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(run.err.empty());
  CHECK(file_exists(shaded));
  CHECK(file_exists(ao));
  CHECK(file_exists(depth));
  CHECK(file_exists(normals));
  const std::string json = read_text(stats);
  CHECK(json_value(json, "simd") == "\"scalar\"");
  CHECK(json_value(json, "threads") == "2");
  CHECK(frame_count(json) == 2);
  const std::string camera = json_value(json, "camera");
  for (const char* flag : {"--eye", "--target", "--up", "--fov", "--near", "--far"}) {
    INFO(camera);
    CHECK(camera.find(flag) != std::string::npos);
  }
}

TEST_CASE("a glTF file with --camera by name and by index", "[cli]") {
  const std::string scene = write_camera_gltf();
  for (const char* camera : {"front", "1", "0"}) {
    const std::string stats = fresh("cli_camera.json");
    const Run run = softao_cli("render " + scene + " " + kSmall + " --camera " + camera +
                               " --stats-json " + stats);
    INFO(camera << ": " << run.err);
    if (std::string(camera) == "1") {
      // Only one camera: index 1 does not exist.
      CHECK(run.exit_code == 2);
      CHECK(is_one_error_line(run.err));
      CHECK_FALSE(file_exists(stats));
      continue;
    }
    REQUIRE(run.exit_code == 0);
    const std::string json = read_text(stats);
    CHECK(json_value(json, "triangles_in") == "1");
    CHECK(json_value(json, "camera").find("--eye 0,0,3") != std::string::npos);
  }
  const Run missing = softao_cli("render " + scene + " " + kSmall + " --camera nosuchcamera");
  CHECK(missing.exit_code == 2);
  CHECK(is_one_error_line(missing.err));
  CHECK(missing.err.find("nosuchcamera") != std::string::npos);
}

TEST_CASE("every AO and blur mode renders", "[cli]") {
  for (const char* mode : {"none", "ssao", "hbao", "unsharp"}) {
    for (const char* blur : {"none", "gaussian", "bilateral"}) {
      const std::string ao = fresh("cli_mode.pfm");
      const Run run = softao_cli(std::string("render ") + kSmall + " --ao " + mode + " --blur " +
                                 blur + " --ao-out " + ao);
      INFO(mode << " " << blur << ": " << run.err);
      CHECK(run.exit_code == 0);
      CHECK(file_exists(ao));
    }
  }
  const std::string stats = fresh("cli_raytrace.json");
  const Run raytrace = softao_cli(std::string("render ") + kSmall +
                                  " --ao raytrace --samples 4 --stats-json " + stats);
  INFO(raytrace.err);
  if (raytrace.exit_code != 0) {  // a build without Embree
    CHECK(raytrace.exit_code == 2);
    CHECK(is_one_error_line(raytrace.err));
    CHECK(raytrace.err.find("Embree") != std::string::npos);
    CHECK_FALSE(file_exists(stats));
  } else {
    const std::string json = read_text(stats);
    CHECK(std::stod(json_value(json, "prepare_ms")) > 0.0);
    CHECK(json_value(json, "blur") == "\"none\"");  // raytrace defaults to no blur
    CHECK(json_value(json, "samples") == "4");
    CHECK(json_value(json, "blur_ms") == "0.0000");
  }
}

TEST_CASE("--flag=value, options around SCENE, and the last flag wins", "[cli]") {
  const std::string stats = fresh("cli_forms.json");
  const Run run = softao_cli("render --size=16x8 --ao=ssao --stats-json=" + stats +
                             " builtin:default --size 40x30 --threads=1 --size=64x48 --ao none");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const std::string json = read_text(stats);
  CHECK(json_value(json, "width") == "64");
  CHECK(json_value(json, "height") == "48");
  CHECK(json_value(json, "threads") == "1");
  CHECK(json_value(json, "mode") == "\"none\"");
  CHECK(json_value(json, "ao_ms") == "0.0000");
}

TEST_CASE("stats JSON has every contract key and one frame per --repeat", "[cli]") {
  for (const int repeat : {1, 3}) {
    const std::string stats = fresh("cli_stats.json");
    const Run run = softao_cli(std::string("render ") + kSmall + " --repeat " +
                               std::to_string(repeat) + " --stats-json " + stats);
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const std::string json = read_text(stats);
    INFO(json);
    for (const std::string& key : kContractKeys) {
      INFO(key);
      CHECK(has_key(json, key));
    }
    CHECK(frame_count(json) == static_cast<std::size_t>(repeat));
    CHECK(json_value(json, "width") == "64");
    const std::string simd = json_value(json, "simd");
    CHECK((simd == "\"avx2\"" || simd == "\"scalar\""));
    CHECK(std::stod(json_value(json, "frame_min_ms")) <= std::stod(json_value(json, "frame_ms")));
    CHECK(std::stoull(json_value(json, "triangles_in")) > 0);
    CHECK(json.front() == '{');
  }
  const Run to_stdout = softao_cli(std::string("render ") + kSmall + " --stats-json -");
  CHECK(to_stdout.exit_code == 0);
  CHECK(has_key(to_stdout.out, "frame_ms"));
}

TEST_CASE("--simd avx512 is opt-in: reported when it ran, one line where the CPU lacks it",
          "[cli]") {
  const std::string stats = fresh("cli_avx512.json");
  const std::string image = fresh("cli_avx512.ppm");
  const Run run = softao_cli(std::string("render ") + kSmall + " --simd avx512 --stats-json " +
                             stats + " -o " + image);
  if (softao::cpu_has_avx512()) {
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(json_value(read_text(stats), "simd") == "\"avx512\"");
    CHECK(json_value(read_text(stats), "simd_requested") == "\"avx512\"");
  } else {
    CHECK(run.exit_code != 0);
    CHECK(is_one_error_line(run.err));
    CHECK(run.err.find("avx512") != std::string::npos);
    CHECK_FALSE(file_exists(image));
  }
}

TEST_CASE("PFM and PPM outputs have the right header and size", "[cli]") {
  const std::string shaded = fresh("cli_size.ppm");
  const std::string ao = fresh("cli_size_ao.pfm");
  const std::string depth = fresh("cli_size_depth.pfm");
  const std::string normals = fresh("cli_size_normals.pfm");
  const Run run =
      softao_cli(std::string("render ") + kSmall + " --ao none -o " + shaded + " --ao-out " + ao +
                 " --depth-out " + depth + " --normal-out " + normals);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const std::size_t pixels = 64 * 48;

  const std::string ppm = read_text(shaded);
  CHECK(ppm.rfind("P6\n64 48\n255\n", 0) == 0);
  CHECK(ppm.size() == std::string("P6\n64 48\n255\n").size() + pixels * 3);

  const std::string one = "Pf\n64 48\n-1.0\n";
  const std::string three = "PF\n64 48\n-1.0\n";
  const std::string ao_bytes = read_text(ao);
  CHECK(ao_bytes.rfind(one, 0) == 0);
  CHECK(ao_bytes.size() == one.size() + pixels * 4);
  CHECK(read_text(depth).rfind(one, 0) == 0);
  CHECK(read_text(depth).size() == one.size() + pixels * 4);
  CHECK(read_text(normals).rfind(three, 0) == 0);
  CHECK(read_text(normals).size() == three.size() + pixels * 12);

  // --ao none: the AO term is 1 everywhere.
  std::vector<float> values;
  int w = 0, h = 0, c = 0;
  REQUIRE(softao::read_pfm(ao, values, w, h, c).ok());
  bool all_one = true;
  for (const float v : values) all_one = all_one && v == 1.0f;
  CHECK(all_one);
  // Depth: background 0, geometry positive, nothing negative.
  REQUIRE(softao::read_pfm(depth, values, w, h, c).ok());
  bool valid = true;
  bool some_geometry = false;
  for (const float v : values) {
    valid = valid && v >= 0.0f;
    some_geometry = some_geometry || v > 0.0f;
  }
  CHECK(valid);
  CHECK(some_geometry);
}

TEST_CASE("PNG outputs for every image flag", "[cli]") {
  const std::vector<std::string> files = {fresh("cli_png.png"), fresh("cli_png_ao.png"),
                                          fresh("cli_png_depth.png"), fresh("cli_png_n.png")};
  const Run run = softao_cli(std::string("render ") + kSmall + " -o " + files[0] + " --ao-out " +
                             files[1] + " --depth-out " + files[2] + " --normal-out " + files[3]);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  for (const std::string& file : files) {
    INFO(file);
    CHECK(read_text(file).rfind("\x89PNG", 0) == 0);
  }
}

TEST_CASE("bad input: exit 2, one line naming the culprit, no file left behind", "[cli]") {
  const std::string scratch = temp_path("cli_bad");
  std::filesystem::remove_all(scratch);
  std::filesystem::create_directories(scratch);
  const std::string malformed = scratch + "/malformed.gltf";
  std::ofstream(malformed) << "{ this is not json";

  struct Case {
    std::string args;
    std::vector<std::string> mentions;  // substrings the error line must contain
  };
  const std::vector<Case> cases = {
      {"--fov 180", {"--fov", "'180'"}},
      {"--fov 0", {"--fov", "'0'"}},
      {"--fov abc", {"--fov", "'abc'"}},
      {"--fov 60x", {"--fov", "'60x'"}},
      {"--fov nan", {"--fov", "'nan'"}},
      {"--fov inf", {"--fov", "'inf'"}},
      {"--fov=", {"--fov", "''"}},
      {"--size 0x5", {"--size", "'0x5'"}},
      {"--size 64", {"--size", "'64'"}},
      {"--size 16385x10", {"--size", "'16385x10'"}},
      {"--size 64x48x", {"--size", "'64x48x'"}},
      {"--threads 0", {"--threads", "'0'"}},
      {"--threads -1", {"--threads", "'-1'"}},
      {"--threads 2.5", {"--threads", "'2.5'"}},
      {"--near 5 --far 1", {"--near", "--far"}},
      {"--near 1 --far 1", {"--near", "--far"}},
      {"--near 0", {"--near", "'0'"}},
      {"--directions 0", {"--directions", "'0'"}},
      {"--directions 65", {"--directions", "'65'"}},
      {"--steps 0", {"--steps", "'0'"}},
      {"--steps 65", {"--steps", "'65'"}},
      {"--samples 0", {"--samples", "'0'"}},
      {"--samples 4097", {"--samples", "'4097'"}},
      {"--ao ssao --samples 300", {"--samples", "'300'"}},
      {"--blur-radius 65", {"--blur-radius", "'65'"}},
      {"--blur-radius -1", {"--blur-radius", "'-1'"}},
      {"--radius 0", {"--radius", "'0'"}},
      {"--radius -1", {"--radius", "'-1'"}},
      {"--radius 1e-60", {"--radius", "'1e-60'"}},
      {"--angle-bias 2", {"--angle-bias", "'2'"}},
      {"--attenuation -1", {"--attenuation", "'-1'"}},
      {"--repeat 0", {"--repeat", "'0'"}},
      {"--ao foo", {"--ao", "'foo'"}},
      {"--blur foo", {"--blur", "'foo'"}},
      {"--simd foo", {"--simd", "'foo'"}},
      {"--eye 1,2", {"--eye", "'1,2'"}},
      {"--eye 1,2,x", {"--eye", "'1,2,x'"}},
      {"--up 0,0,0", {"--up", "'0,0,0'"}},
      {"--eye 0,0,0 --target 0,0,0", {"eye"}},
      {"--bogus 3", {"--bogus"}},
      {"--bogus=3", {"--bogus"}},
      {"-x", {"-x"}},
      {"--list-builtins=yes", {"--list-builtins"}},
      {"--fov", {"--fov"}},
      {"--ao-out " + scratch + "/a.exr", {"--ao-out", "a.exr"}},
      {"--depth-out " + scratch + "/d.ppm", {"--depth-out", "d.ppm"}},
      {"--normal-out " + scratch + "/n.jpg", {"--normal-out", "n.jpg"}},
      {"--stats-json " + scratch + "/nofolder/s.json", {"--stats-json", "nofolder"}},
      {"--ao-out " + scratch + "/same.png --depth-out " + scratch + "/same.png", {"same.png"}},
      {scratch + "/missing.gltf", {"missing.gltf"}},
      {scratch + "/scene.obj", {"scene.obj"}},
      {malformed, {"malformed.gltf"}},
      {"builtin:nosuchscene", {"nosuchscene"}},
      {"builtin:default builtin:default", {"builtin:default"}},
  };
  int index = 0;
  for (const Case& c : cases) {
    const std::string shaded = scratch + "/out" + std::to_string(index) + ".ppm";
    const std::string stats = scratch + "/stats" + std::to_string(index) + ".json";
    ++index;
    const Run run =
        softao_cli("render --size 64x48 -o " + shaded + " --stats-json " + stats + " " + c.args);
    INFO(c.args << " -> exit " << run.exit_code << ", stderr: " << run.err);
    CHECK(run.exit_code == 2);
    CHECK(is_one_error_line(run.err));
    for (const std::string& mention : c.mentions) CHECK(run.err.find(mention) != std::string::npos);
    CHECK_FALSE(file_exists(shaded));
    CHECK_FALSE(file_exists(stats));
  }
  // -o with a wrong extension, on its own.
  const Run jpeg = softao_cli("render --size 64x48 -o " + scratch + "/x.jpg");
  CHECK(jpeg.exit_code == 2);
  CHECK(is_one_error_line(jpeg.err));
  CHECK(jpeg.err.find("x.jpg") != std::string::npos);
  CHECK_FALSE(file_exists(scratch + "/x.jpg"));
  // Nothing at all was created in the scratch folder except the malformed scene.
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(scratch)) ++entries;
  CHECK(entries == 1);
}
