// softao — scenes generated in code, so the renderer works with no data files.
//
// All geometry is Y-up, a few units across, front faces counter-clockwise seen from outside.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "softao/scene.hpp"

namespace softao {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxCitySize = 2048;  // 2048² boxes ≈ 50 M triangles, ~0.6 GB of instances

// ---------------------------------------------------------------------------------------------
// Geometry helpers (mesh space).

// A quad p0 p1 p2 p3, counter-clockwise seen from the side it faces.
void add_quad(Mesh& mesh, glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec3 p3) {
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), {p0, p1, p2, p3});
  mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// An axis-aligned box, 8 shared corners, 12 triangles facing outwards.
void add_box(Mesh& mesh, glm::vec3 lo, glm::vec3 hi) {
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  // Corner c has x from bit 0, y from bit 1, z from bit 2.
  for (int c = 0; c < 8; ++c) {
    mesh.positions.emplace_back((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y,
                                (c & 4) ? hi.z : lo.z);
  }
  // Each face as a counter-clockwise quad seen from outside.
  static constexpr std::uint32_t kFaces[6][4] = {
      {1, 3, 7, 5},  // +X
      {0, 4, 6, 2},  // -X
      {2, 6, 7, 3},  // +Y
      {0, 1, 5, 4},  // -Y
      {4, 5, 7, 6},  // +Z
      {0, 2, 3, 1},  // -Z
  };
  for (const auto& face : kFaces) {
    mesh.indices.insert(mesh.indices.end(), {base + face[0], base + face[1], base + face[2],
                                             base + face[0], base + face[2], base + face[3]});
  }
}

// A UV sphere, `slices` around Y and `stacks` from pole to pole, facing outwards.
void add_sphere(Mesh& mesh, glm::vec3 centre, float radius, int slices, int stacks) {
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  for (int j = 0; j <= stacks; ++j) {
    const double theta = kPi * j / stacks;  // 0 at +Y
    for (int i = 0; i <= slices; ++i) {
      const double phi = 2.0 * kPi * i / slices;
      const glm::dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta),
                         std::sin(theta) * std::cos(phi));
      mesh.positions.push_back(centre + radius * glm::vec3(d));
    }
  }
  const auto row = static_cast<std::uint32_t>(slices + 1);
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a =
          base + static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
      const std::uint32_t b = a + row;  // one stack lower
      // Seen from outside, +phi runs to the right and the lower stack lies below: a, b, b+1 is CCW.
      if (j != 0) mesh.indices.insert(mesh.indices.end(), {a, b, a + 1});
      if (j != stacks - 1) mesh.indices.insert(mesh.indices.end(), {a + 1, b, b + 1});
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Scene assembly.

class Builder {
 public:
  explicit Builder(Scene& scene) : scene_(scene) { scene_ = Scene(); }

  std::uint32_t material(const std::string& name, glm::vec3 rgb, bool double_sided) {
    scene_.materials.push_back(Material{name, glm::vec4(rgb, 1.0f), double_sided});
    return static_cast<std::uint32_t>(scene_.materials.size() - 1);
  }

  std::uint32_t mesh(Mesh mesh, std::uint32_t material_index) {
    mesh.material = material_index;
    scene_.meshes.push_back(std::move(mesh));
    return static_cast<std::uint32_t>(scene_.meshes.size() - 1);
  }

  void instance(std::uint32_t mesh_index, const glm::dmat4& world = glm::dmat4(1.0)) {
    scene_.instances.push_back(Instance{mesh_index, world});
  }

  // A mesh placed once with the identity transform.
  void place(const std::string& name, Mesh mesh_data, std::uint32_t material_index) {
    mesh_data.name = name;
    instance(mesh(std::move(mesh_data), material_index));
  }

  void camera(const std::string& name, glm::dvec3 eye, glm::dvec3 target, double yfov_degrees) {
    SceneCamera camera;
    camera.name = name;
    camera.world = glm::inverse(glm::lookAt(eye, target, glm::dvec3(0.0, 1.0, 0.0)));
    camera.yfov = yfov_degrees * kPi / 180.0;
    camera.znear = 0.05;
    camera.zfar = 100.0;
    scene_.cameras.push_back(camera);
  }

 private:
  Scene& scene_;
};

Mesh box_mesh(glm::vec3 lo, glm::vec3 hi) {
  Mesh mesh;
  add_box(mesh, lo, hi);
  return mesh;
}

// An upward-facing floor quad at height y.
Mesh floor_mesh(float x0, float x1, float z0, float z1, float y) {
  Mesh mesh;
  add_quad(mesh, {x0, y, z1}, {x1, y, z1}, {x1, y, z0}, {x0, y, z0});
  return mesh;
}

// A box standing on y = 0 with its footprint centred at (x, z), turned by `degrees` about Y.
glm::dmat4 standing(double x, double z, double degrees) {
  return glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(x, 0.0, z)), degrees * kPi / 180.0,
                     glm::dvec3(0.0, 1.0, 0.0));
}

void make_default(Scene& scene) {
  Builder b(scene);
  const auto floor = b.material("floor", {0.80f, 0.78f, 0.74f}, true);
  const auto wall = b.material("wall", {0.90f, 0.88f, 0.82f}, true);
  const auto red = b.material("red box", {0.80f, 0.25f, 0.20f}, false);
  const auto blue = b.material("blue box", {0.25f, 0.40f, 0.80f}, false);
  const auto gold = b.material("sphere", {0.85f, 0.65f, 0.25f}, false);
  const auto green = b.material("green box", {0.30f, 0.65f, 0.35f}, false);

  b.place("floor", floor_mesh(-4.0f, 4.0f, -2.0f, 3.0f, 0.0f), floor);
  Mesh back;
  add_quad(back, {-4.0f, 0.0f, -2.0f}, {4.0f, 0.0f, -2.0f}, {4.0f, 3.0f, -2.0f},
           {-4.0f, 3.0f, -2.0f});  // faces +Z
  b.place("back wall", std::move(back), wall);

  // A cube, a tall box leaning close to the wall, a small box stacked for a contact crease.
  const auto cube = b.mesh(box_mesh({-0.5f, 0.0f, -0.5f}, {0.5f, 1.0f, 0.5f}), red);
  b.instance(cube, standing(-1.6, 0.4, 20.0));
  const auto tall = b.mesh(box_mesh({-0.4f, 0.0f, -0.4f}, {0.4f, 2.2f, 0.4f}), blue);
  b.instance(tall, standing(0.2, -1.45, -10.0));
  const auto small = b.mesh(box_mesh({-0.3f, 0.0f, -0.3f}, {0.3f, 0.6f, 0.3f}), green);
  b.instance(small, standing(-1.55, 0.4, -15.0) *
                        glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 1.0, 0.0)));
  b.instance(small, standing(2.6, -1.55, 35.0));
  Mesh sphere;
  add_sphere(sphere, {1.3f, 0.8f, 0.6f}, 0.8f, 48, 24);  // resting on the floor
  b.place("sphere", std::move(sphere), gold);
}

void make_cornell(Scene& scene) {
  Builder b(scene);
  const auto white = b.material("white wall", {0.75f, 0.75f, 0.72f}, true);
  const auto red = b.material("red wall", {0.65f, 0.06f, 0.05f}, true);
  const auto green = b.material("green wall", {0.12f, 0.45f, 0.15f}, true);
  const auto boxes = b.material("boxes", {0.72f, 0.70f, 0.66f}, false);

  // Room x, z in [-1, 1], y in [0, 2], open towards +Z; faces point into the room.
  Mesh room;
  add_quad(room, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, {-1, 0, -1});    // floor, faces +Y
  add_quad(room, {-1, 2, -1}, {1, 2, -1}, {1, 2, 1}, {-1, 2, 1});    // ceiling, faces -Y
  add_quad(room, {-1, 0, -1}, {1, 0, -1}, {1, 2, -1}, {-1, 2, -1});  // back wall, faces +Z
  b.place("floor, ceiling, back wall", std::move(room), white);
  Mesh left;
  add_quad(left, {-1, 0, 1}, {-1, 0, -1}, {-1, 2, -1}, {-1, 2, 1});  // faces +X
  b.place("left wall", std::move(left), red);
  Mesh right;
  add_quad(right, {1, 0, -1}, {1, 0, 1}, {1, 2, 1}, {1, 2, -1});  // faces -X
  b.place("right wall", std::move(right), green);

  const auto tall = b.mesh(box_mesh({-0.3f, 0.0f, -0.3f}, {0.3f, 1.2f, 0.3f}), boxes);
  b.instance(tall, standing(-0.35, -0.35, 17.0));
  const auto short_box = b.mesh(box_mesh({-0.3f, 0.0f, -0.3f}, {0.3f, 0.6f, 0.3f}), boxes);
  b.instance(short_box, standing(0.4, 0.35, -18.0));

  // The default framing looks from above the ceiling; this camera looks in through the opening.
  b.camera("front", {0.0, 1.0, 3.7}, {0.0, 1.0, 0.0}, 40.0);
}

void make_spheres(Scene& scene) {
  Builder b(scene);
  const auto ground = b.material("ground", {0.78f, 0.78f, 0.78f}, true);
  b.place("ground", floor_mesh(-4.0f, 4.0f, -3.0f, 3.0f, 0.0f), ground);

  struct Ball {
    float x, z, radius;
    glm::vec3 colour;
  };
  const Ball balls[] = {
      {-2.2f, 0.3f, 0.8f, {0.85f, 0.30f, 0.25f}}, {-0.5f, -0.6f, 1.0f, {0.30f, 0.55f, 0.85f}},
      {1.2f, 0.6f, 0.6f, {0.35f, 0.75f, 0.35f}},  {2.4f, -0.8f, 0.9f, {0.90f, 0.75f, 0.30f}},
      {0.4f, 1.6f, 0.35f, {0.70f, 0.40f, 0.80f}}, {-1.3f, 1.7f, 0.45f, {0.90f, 0.55f, 0.20f}},
  };
  int index = 0;
  for (const Ball& ball : balls) {
    const std::string name = "sphere " + std::to_string(index++);
    Mesh sphere;
    add_sphere(sphere, {ball.x, ball.radius, ball.z}, ball.radius, 48, 24);  // touching y = 0
    b.place(name, std::move(sphere), b.material(name, ball.colour, false));
  }
}

// Deterministic hash → [0, 1): the city must be identical on every run and machine.
double hash_unit(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0);
}

// N×N buildings on an 8×8 ground: one unit-box mesh, placed and scaled per instance.
void make_city(Scene& scene, int n) {
  Builder b(scene);
  const auto ground = b.material("ground", {0.55f, 0.57f, 0.55f}, false);
  const auto buildings = b.material("buildings", {0.82f, 0.78f, 0.70f}, false);
  const double half = 4.0;
  b.place("ground", floor_mesh(-4.1f, 4.1f, -4.1f, 4.1f, 0.0f), ground);
  Mesh unit = box_mesh({-0.5f, 0.0f, -0.5f}, {0.5f, 1.0f, 0.5f});
  unit.name = "building";
  const auto box = b.mesh(std::move(unit), buildings);

  scene.instances.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) + 1);
  const double cell = 2.0 * half / n;
  for (int row = 0; row < n; ++row) {
    for (int column = 0; column < n; ++column) {
      const std::uint64_t id = static_cast<std::uint64_t>(row) * static_cast<std::uint64_t>(n) +
                               static_cast<std::uint64_t>(column);
      const double footprint = cell * (0.55 + 0.3 * hash_unit(2 * id));
      const double r = hash_unit(2 * id + 1);
      const double height = cell * (0.5 + 4.0 * r * r * r);  // mostly low, a few towers
      glm::dmat4 world(1.0);
      world[0][0] = footprint;
      world[1][1] = height;
      world[2][2] = footprint;
      world[3] = glm::dvec4(-half + (column + 0.5) * cell, 0.0, -half + (row + 0.5) * cell, 1.0);
      b.instance(box, world);
    }
  }
}

std::string valid_names() {
  std::string names;
  for (const auto& entry : builtin_scene_list()) names += (names.empty() ? "" : ", ") + entry.first;
  return names;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> builtin_scene_list() {
  return {
      {"default", "boxes and a sphere on a floor in front of a wall (what `softao render` shows)"},
      {"cornell", "a Cornell-style room open towards +Z with a tall and a short box"},
      {"spheres", "six spheres of different sizes resting on a plane"},
      {"city:N",
       "N x N boxes of varied heights on a ground plane, 12 N^2 + 2 triangles (1 <= N <= 2048)"},
  };
}

Status make_builtin_scene(const std::string& name, Scene& out) {
  out = Scene();
  if (name == "default") {
    make_default(out);
  } else if (name == "cornell") {
    make_cornell(out);
  } else if (name == "spheres") {
    make_spheres(out);
  } else if (name.rfind("city:", 0) == 0) {
    const std::string digits = name.substr(5);
    int n = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (digits.empty() || error != std::errc() || end != digits.data() + digits.size() || n < 1 ||
        n > kMaxCitySize) {
      return Status::error("builtin scene '" + name + "': N must be an integer in [1, " +
                           std::to_string(kMaxCitySize) + "], got '" + digits + "'");
    }
    try {
      make_city(out, n);
    } catch (const std::bad_alloc&) {
      out = Scene();
      return Status::error("builtin scene '" + name + "': out of memory");
    }
  } else {
    return Status::error("unknown builtin scene '" + name + "' (valid: " + valid_names() + ")");
  }
  return Status();
}

}  // namespace softao
