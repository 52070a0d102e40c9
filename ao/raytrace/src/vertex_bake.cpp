// softao — baking per-vertex ambient occlusion with Embree (softao bake). See vertex_ao.hpp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "embree_world_internal.hpp"
#include "softao/vertex_ao.hpp"

namespace softao {
namespace {

using namespace vertex_ao_detail;

constexpr int kMaxSamples = 1 << 16;
constexpr std::size_t kBatchVertices = std::size_t{1} << 14;  // progress granularity
constexpr std::size_t kChunkVertices = 64;                    // one parallel_for index

// Where one vertex's rays start, and what they are about.
struct VertexJob {
  glm::dvec3 origin;      // relative to the BVH origin
  glm::dvec3 normal;      // unit, world space
  std::uint64_t key = 0;  // global vertex index: seeds the sample sequence
  float* out = nullptr;
};

// World-space geometry of one instance's vertices: positions, the area-weighted normal sum and
// the area-weighted mean of (incident triangle centroid - vertex).
struct InstanceVertices {
  std::vector<glm::dvec3> position;
  std::vector<glm::dvec3> normal_sum;
  std::vector<glm::dvec3> inward_sum;
  std::vector<double> area_sum;
};

double mirror_sign(const glm::dmat4& world) {
  return glm::determinant(glm::dmat3(world)) < 0.0 ? -1.0 : 1.0;
}

Status gather_instance(const Scene& scene, std::size_t instance_index, InstanceVertices& out) {
  const Instance& instance = scene.instances[instance_index];
  const Mesh& mesh = scene.meshes[instance.mesh];
  const std::size_t count = mesh.positions.size();
  out.position.resize(count);
  out.normal_sum.assign(count, glm::dvec3(0.0));
  out.inward_sum.assign(count, glm::dvec3(0.0));
  out.area_sum.assign(count, 0.0);
  for (std::size_t v = 0; v < count; ++v) {
    out.position[v] = to_world(instance.world, mesh.positions[v]);
    if (!finite3(out.position[v])) {
      return Status::error("bake: instance " + std::to_string(instance_index) + " (mesh '" +
                           mesh.name + "') vertex " + std::to_string(v) +
                           " has a non-finite world position");
    }
  }
  // cross(M a, M b) = det(M) M^-T cross(a, b): the sign keeps the front side of mirrored copies.
  const double sign = mirror_sign(instance.world);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t* corner = &mesh.indices[3 * t];
    const glm::dvec3& p0 = out.position[corner[0]];
    const glm::dvec3& p1 = out.position[corner[1]];
    const glm::dvec3& p2 = out.position[corner[2]];
    const glm::dvec3 cross = glm::cross(p1 - p0, p2 - p0) * sign;  // length = 2 × area
    const double weight = glm::length(cross);
    if (!(weight > 0.0)) continue;  // degenerate: no normal, no interior
    const glm::dvec3 centroid = (p0 + p1 + p2) / 3.0;
    for (int c = 0; c < 3; ++c) {
      out.normal_sum[corner[c]] += cross;
      out.inward_sum[corner[c]] += weight * (centroid - out.position[corner[c]]);
      out.area_sum[corner[c]] += weight;
    }
  }
  return {};
}

// The ray origin of a vertex: nudged by s towards its triangles' interior and lifted by 2 s + ε
// along n, s = min(1e-3 R, 1e-2 × the distance to that interior). At a concave corner the
// neighbouring walls are then at ≈ s, in front of every ray; at a convex corner the point is
// outside the solid, since the nudge goes at most s against n. ε = 1e-5 × the scene radius
// keeps the lift clear of float rounding (~6e-8 of the coordinates relative to the BVH origin).
bool make_job(const InstanceVertices& vertices, std::size_t v, const EmbreeWorld& world,
              float radius, VertexJob& job) {
  const double normal_length = glm::length(vertices.normal_sum[v]);
  if (!(vertices.area_sum[v] > 0.0) || !(normal_length > 0.0)) return false;
  job.normal = vertices.normal_sum[v] / normal_length;
  const glm::dvec3 inward = vertices.inward_sum[v] / vertices.area_sum[v];
  const double inward_length = glm::length(inward);
  const double nudge = std::min(1e-3 * static_cast<double>(radius), 1e-2 * inward_length);
  const double epsilon = 1e-5 * world.scene_radius();
  glm::dvec3 origin = vertices.position[v] + job.normal * (2.0 * nudge + epsilon);
  if (inward_length > 0.0) origin += inward * (nudge / inward_length);
  job.origin = origin - world.origin();
  return true;
}

float vertex_ao(const EmbreeWorld& world, const VertexJob& job, float radius, int samples) {
  glm::dvec3 tangent, bitangent;
  tangent_basis(job.normal, tangent, bitangent);
  const RotatedHammersley sequence(job.key, samples);
  const float near_t = static_cast<float>(1e-7 * world.scene_radius());
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  int open = 0;
  for (int s = 0; s < samples; ++s) {
    const glm::dvec3 local = cosine_direction_local(sequence.point(s));
    const glm::dvec3 direction = tangent * local.x + bitangent * local.y + job.normal * local.z;
    RTCRay ray = occlusion_ray(job.origin, direction, near_t, radius);
    rtcOccluded1(world.scene(), &context, &ray);
    if (ray.tfar >= 0.0f) ++open;  // Embree sets tfar = -inf on an occluded ray
  }
  return static_cast<float>(static_cast<double>(open) / static_cast<double>(samples));
}

void run_batch(Context& context, const EmbreeWorld& world, const std::vector<VertexJob>& jobs,
               float radius, int samples) {
  const std::size_t chunks = (jobs.size() + kChunkVertices - 1) / kChunkVertices;
  context.pool().parallel_for(chunks, [&](std::size_t chunk, int) {
    const std::size_t end = std::min(jobs.size(), (chunk + 1) * kChunkVertices);
    for (std::size_t j = chunk * kChunkVertices; j < end; ++j) {
      *jobs[j].out = vertex_ao(world, jobs[j], radius, samples);
    }
  });
}

// The world-space copy of instance i's mesh, AO still to be filled (1 = no rays, e.g. isolated).
Mesh world_copy(const Scene& scene, std::size_t instance_index,
                const std::vector<glm::dvec3>& position) {
  const Instance& instance = scene.instances[instance_index];
  const Mesh& source = scene.meshes[instance.mesh];
  Mesh mesh;
  mesh.name =
      (source.name.empty() ? std::string("mesh ") + std::to_string(instance.mesh) : source.name) +
      " (instance " + std::to_string(instance_index) + ")";
  mesh.material = source.material;
  mesh.positions.reserve(position.size());
  for (const glm::dvec3& p : position) mesh.positions.emplace_back(glm::vec3(p));
  mesh.indices = source.indices;
  if (mirror_sign(instance.world) < 0.0) {  // identity transform now: keep front faces front
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
    }
  }
  mesh.vertex_ao.assign(position.size(), 1.0f);
  return mesh;
}

}  // namespace

Status bake_vertex_ao(Context& context, const Scene& scene, const BakeSettings& settings,
                      const BakeProgress& progress, Scene& out, BakeInfo* info) {
  out = Scene();
  if (!(settings.radius > 0.0f) || !std::isfinite(settings.radius)) {
    return Status::error("bake: --radius must be a positive finite number, got " +
                         std::to_string(settings.radius));
  }
  if (settings.samples < 1 || settings.samples > kMaxSamples) {
    return Status::error("bake: --samples must be in [1, " + std::to_string(kMaxSamples) +
                         "], got " + std::to_string(settings.samples));
  }
  BakeInfo counts;
  EmbreeWorld world;
  const auto build_start = std::chrono::steady_clock::now();
  if (Status status = world.build(context, scene, "bake"); !status) return status;
  counts.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - build_start)
          .count();

  std::uint64_t total = 0;
  for (const Instance& instance : scene.instances) {
    total += scene.meshes[instance.mesh].positions.size();
  }

  Scene baked;
  baked.materials = scene.materials;
  baked.cameras = scene.cameras;
  baked.meshes.reserve(scene.instances.size());
  baked.instances.reserve(scene.instances.size());

  // Meshes are created up front, so the jobs' output pointers stay valid.
  InstanceVertices vertices;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Mesh& source = scene.meshes[scene.instances[i].mesh];
    std::vector<glm::dvec3> position(source.positions.size());
    for (std::size_t v = 0; v < position.size(); ++v) {
      position[v] = to_world(scene.instances[i].world, source.positions[v]);
    }
    baked.meshes.push_back(world_copy(scene, i, position));
    baked.instances.push_back(Instance{static_cast<std::uint32_t>(i), glm::dmat4(1.0)});
  }

  std::vector<VertexJob> jobs;
  jobs.reserve(kBatchVertices + 1024);
  std::uint64_t key = 0;
  std::uint64_t done = 0;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    if (Status status = gather_instance(scene, i, vertices); !status) return status;
    Mesh& mesh = baked.meshes[i];
    for (std::size_t v = 0; v < vertices.position.size(); ++v, ++key) {
      VertexJob job;
      if (!make_job(vertices, v, world, settings.radius, job)) {
        ++counts.isolated;  // keeps k_A = 1
        continue;
      }
      job.key = key;
      job.out = &mesh.vertex_ao[v];
      jobs.push_back(job);
    }
    done += vertices.position.size();
    const bool last = i + 1 == scene.instances.size();
    if (jobs.size() >= kBatchVertices || last) {
      run_batch(context, world, jobs, settings.radius, settings.samples);
      counts.rays +=
          static_cast<std::uint64_t>(jobs.size()) * static_cast<std::uint64_t>(settings.samples);
      jobs.clear();
      if (progress) progress(done, total);
    }
  }
  counts.vertices = total;
  out = std::move(baked);
  if (info != nullptr) *info = counts;
  return {};
}

}  // namespace softao
