// softao — the rasterizer's frame orchestration: transform, setup/bin, raster, resolve.
#include "softao/rasterizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "raster_internal.hpp"
#include "setup.hpp"

namespace softao {

using namespace raster;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kTransformBatch = 16384;  // vertices per transform task

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

// Either a vertex range of one large mesh (whole_instances false), or several consecutive small
// instances transformed whole: tasks of at least a batch keep the pool's per-task cost and the
// false sharing at task borders negligible when a scene holds 1e5 instances of a 24-vertex box.
struct TransformTask {
  std::size_t first_instance = 0, instance_count = 0;
  bool whole_instances = false;
  std::size_t begin = 0, end = 0;  // mesh-local vertex range (whole_instances false)
};

}  // namespace

Projection make_projection(const Camera& camera, int width, int height) {
  Projection p;
  p.width = width;
  p.height = height;
  const double tan_y = std::tan(camera.fov_y_deg * kPi / 360.0);
  p.tan_half_fov_y = static_cast<float>(tan_y);
  p.tan_half_fov_x = static_cast<float>(tan_y * width / height);
  p.znear = static_cast<float>(camera.znear);
  p.zfar = static_cast<float>(camera.zfar);
  return p;
}

struct Rasterizer::Impl {
  explicit Impl(Context& c) : context(c), kernels(kernels_for(c.simd())) {}

  static const Kernels& kernels_for(SimdPath path) {
    switch (path) {
      case SimdPath::kScalar:
        return scalar_kernels();
      case SimdPath::kAvx2:
        return avx2_kernels();
      case SimdPath::kAvx512:
        return avx512_kernels();
    }
    return scalar_kernels();
  }

  Context& context;
  const Kernels& kernels;
  std::vector<InstanceRange> instances;
  std::vector<float> matrices;  // 12 floats per instance: rows of view × world
  std::vector<TransformTask> transform_tasks;
  VertexBuffer vertices;
  std::vector<Chunk> chunks;
  RasterTargets targets;
  std::vector<TileScratch> tile_scratch;  // one per worker
  std::vector<int> reduced_columns;       // block table of the frame's reduced G-buffer
  bool visibility_kept = false;           // targets.inv_w / ids hold the last frame
  std::size_t triangle_total = 0;         // the scene's triangles over all instances
  FlatAttributes attributes;

  // Fills instances, matrices, transform_tasks and triangle_total; sizes vertices. Fails, naming
  // it, for an instance whose mesh index is out of range.
  Status prepare_instances(const Scene& scene, const Camera& camera);
  void compose_instance(std::size_t i, const glm::dmat4& view, const Instance& inst);
  void transform(const ScreenMapping& mapping);
  ResolveOutputs prepare_outputs(const GBufferChannels& channels, GBuffer& out);
  ReducedOutputs prepare_reduced(int factor, bool with_normals, GBuffer& reduced,
                                 std::vector<int>& columns) const;
  void reduce_after_tiles(const ReducedOutputs& out);
  void resolve_fragments(int tx, int ty, std::uint16_t* fragments) const;
};

// Camera-relative: view × world composed in double, so far-away placements keep precision. Only
// the three rows the transform uses, each element summed in glm's order for mat4 * mat4.
void Rasterizer::Impl::compose_instance(std::size_t i, const glm::dmat4& view,
                                        const Instance& inst) {
  const glm::dmat4& w = inst.world;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col) {
      const double m = view[0][row] * w[col][0] + view[1][row] * w[col][1] +
                       view[2][row] * w[col][2] + view[3][row] * w[col][3];
      matrices[12 * i + static_cast<std::size_t>(4 * row + col)] = static_cast<float>(m);
    }
  }
  instances[i].mirrored = glm::determinant(glm::dmat3(w)) < 0.0;
}

Status Rasterizer::Impl::prepare_instances(const Scene& scene, const Camera& camera) {
  const std::size_t n = scene.instances.size();
  instances.resize(n);
  matrices.resize(12 * n);
  transform_tasks.clear();
  std::size_t group_vertices = kTransformBatch;  // vertices in the open group; none is open
  const glm::dmat4 view = camera.view();
  std::size_t first_vertex = 0, first_triangle = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Instance& inst = scene.instances[i];
    // The first bad instance is this one; Scene names it the way validate() does.
    if (inst.mesh >= scene.meshes.size()) {
      return Status::error("scene: " + scene.validate_references().message());
    }
    const Mesh& mesh = scene.meshes[inst.mesh];
    InstanceRange& r = instances[i];
    r.mesh = &mesh;
    r.first_vertex = first_vertex;
    r.first_triangle = first_triangle;
    r.material = mesh.material;
    r.cull_back = !scene.materials[mesh.material].double_sided;
    compose_instance(i, view, inst);
    const std::size_t count = mesh.positions.size();
    if (count >= kTransformBatch) {
      for (std::size_t b = 0; b < count; b += kTransformBatch) {
        TransformTask task;
        task.first_instance = i;
        task.instance_count = 1;
        task.begin = b;
        task.end = std::min(b + kTransformBatch, count);
        transform_tasks.push_back(task);
      }
      group_vertices = kTransformBatch;  // closes any open group
    } else {
      if (group_vertices >= kTransformBatch) {  // open a new group of small instances
        TransformTask task;
        task.first_instance = i;
        task.whole_instances = true;
        transform_tasks.push_back(task);
        group_vertices = 0;
      }
      ++transform_tasks.back().instance_count;
      group_vertices += count;
    }
    first_vertex += count;
    first_triangle += mesh.triangle_count();
  }
  // Setup records vertex indices in 32 bits, and the attribute kernels gather with signed ones.
  if (first_vertex >= 0x7FFFFFFFu) {
    return Status::error("scene: " + std::to_string(first_vertex) +
                         " vertices over all instances; at most 2^31 - 2 are supported");
  }
  vertices.resize(first_vertex);
  triangle_total = first_triangle;
  return {};
}

void Rasterizer::Impl::transform(const ScreenMapping& mapping) {
  context.pool().parallel_for(transform_tasks.size(), [&](std::size_t k, int) {
    const TransformTask& task = transform_tasks[k];
    for (std::size_t n = 0; n < task.instance_count; ++n) {
      const std::size_t i = task.first_instance + n;
      const InstanceRange& r = instances[i];
      const std::size_t begin = task.whole_instances ? 0 : task.begin;
      const std::size_t end = task.whole_instances ? r.mesh->positions.size() : task.end;
      if (end == begin) continue;
      kernels.transform(&r.mesh->positions[begin].x, end - begin, &matrices[12 * i], mapping,
                        vertices, r.first_vertex + begin);
    }
  });
}

// Sizes the requested G-buffer planes (the tile stage fills them) and drops the others.
ResolveOutputs Rasterizer::Impl::prepare_outputs(const GBufferChannels& channels, GBuffer& out) {
  resize_gbuffer(targets.width, targets.height, channels, out);
  ResolveOutputs dst;
  dst.depth = out.depth.data();
  if (channels.normals) dst.normal = out.normal.data();
  if (channels.materials) dst.material = out.material.data();
  return dst;
}

// Diagnostics only: the per-pixel fragment counts, copied to tight rows.
void Rasterizer::Impl::resolve_fragments(int tx, int ty, std::uint16_t* fragments) const {
  const int w = targets.width;
  const bool written = targets.tile_written[static_cast<std::size_t>(ty) * targets.tiles_x + tx];
  const int x0 = tx * kTileSize, y0 = ty * kTileSize;
  const int x1 = std::min(x0 + kTileSize, w), y1 = std::min(y0 + kTileSize, targets.height);
  for (int y = y0; y < y1; ++y) {
    const std::size_t src = static_cast<std::size_t>(y) * targets.stride;
    const std::size_t dst = static_cast<std::size_t>(y) * w;
    for (int x = x0; x < x1; ++x) fragments[dst + x] = written ? targets.fragments[src + x] : 0;
  }
}

namespace {

constexpr int kMaxReducedFactor = 8;

Status check_reduced_factor(const char* who, int factor) {
  if (factor < 1 || factor > kMaxReducedFactor) {
    return Status::error(std::string(who) + ": reduced factor " + std::to_string(factor) +
                         " is outside [1, " + std::to_string(kMaxReducedFactor) + "]");
  }
  return {};
}

}  // namespace

// Sizes the reduced planes and fills the kernels' description of them (`columns` holds the
// block table it points to).
ReducedOutputs Rasterizer::Impl::prepare_reduced(int factor, bool with_normals, GBuffer& reduced,
                                                 std::vector<int>& columns) const {
  resize_reduced_gbuffer(targets.width, targets.height, factor, with_normals, reduced);
  ReducedOutputs out;
  out.factor = factor;
  out.width = reduced.width;
  out.height = reduced.height;
  out.aligned_columns = reduced_block_table(targets.width, reduced.width, factor, columns);
  out.columns = columns.data();
  out.depth = reduced.depth.data();
  if (with_normals) out.normal = reduced.normal.data();
  return out;
}

void Rasterizer::Impl::reduce_after_tiles(const ReducedOutputs& out) {
  const int full_height = targets.height;
  // One index per reduced row: the split never depends on the thread count.
  context.pool().parallel_for(static_cast<std::size_t>(out.height), [&](std::size_t row, int) {
    const int y = static_cast<int>(row);
    kernels.resolve_reduced_row(targets, attributes, out, y,
                                reduced_block_begin(y, full_height, out.height),
                                reduced_block_begin(y + 1, full_height, out.height));
  });
}

Status Rasterizer::resolve_reduced(int factor, bool with_normals, GBuffer& reduced) {
  if (Status s = check_reduced_factor("resolve_reduced", factor); !s) return s;
  Impl& im = *impl_;
  if (im.targets.width < 1 || im.targets.height < 1) {
    return Status::error("resolve_reduced: no frame has been rendered");
  }
  if (!im.visibility_kept) {
    return Status::error(
        "resolve_reduced: the last frame was rendered without GBufferChannels::visibility");
  }
  std::vector<int> columns;
  im.reduce_after_tiles(im.prepare_reduced(factor, with_normals, reduced, columns));
  return {};
}

Rasterizer::Rasterizer(Context& context) : impl_(std::make_unique<Impl>(context)) {}
Rasterizer::~Rasterizer() = default;

Status Rasterizer::render(const Scene& scene, const Camera& camera, int width, int height,
                          const GBufferChannels& channels, GBuffer& out, RasterStats& stats,
                          GBuffer* reduced) {
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide) {
    return Status::error("--size: " + std::to_string(width) + "x" + std::to_string(height) +
                         " is not within 1x1 .. " + std::to_string(kMaxImageSide) + "x" +
                         std::to_string(kMaxImageSide));
  }
  if (Status s = camera.validate(); !s) return s;
  if (channels.reduced_factor != 1) {
    if (Status s = check_reduced_factor("render", channels.reduced_factor); !s) return s;
    if (reduced == nullptr) {
      return Status::error("render: GBufferChannels::reduced_factor needs a reduced G-buffer");
    }
  }
  if (scene.materials.size() > kNoMaterial) {
    return Status::error("scene: more than 65535 materials");
  }
  // A hand-built scene reaches here as it is: its references are checked as they are read (the
  // meshes' materials here, the instances' meshes in prepare_instances, vertex indices in setup),
  // so a bad one is an error rather than an out-of-bounds read, and no pass over 1e5 instances
  // is added for it.
  if (Status s = scene.validate_mesh_materials(); !s) return Status::error("scene: " + s.message());
  Impl& im = *impl_;
  stats = RasterStats{};

  auto start = std::chrono::steady_clock::now();
  const Projection projection = make_projection(camera, width, height);
  ScreenMapping mapping;
  mapping.p00 = 1.0f / projection.tan_half_fov_x;
  mapping.p11 = 1.0f / projection.tan_half_fov_y;
  mapping.half_width = 0.5f * static_cast<float>(width);
  mapping.half_height = 0.5f * static_cast<float>(height);
  mapping.znear = projection.znear;
  mapping.zfar = projection.zfar;
  mapping.guard_min_x = -kGuardBandPixels;
  mapping.guard_max_x = static_cast<float>(width) + kGuardBandPixels;
  mapping.guard_min_y = -kGuardBandPixels;
  mapping.guard_max_y = static_cast<float>(height) + kGuardBandPixels;
  if (Status s = im.prepare_instances(scene, camera); !s) return s;
  // Counted there: a second pass over 1e5 instances (Scene::triangle_count) cost 3% of a city
  // frame.
  stats.triangles_in = im.triangle_total;
  im.transform(mapping);
  stats.transform_ms = elapsed_ms(start);

  start = std::chrono::steady_clock::now();
  RasterTargets& t = im.targets;
  im.visibility_kept = false;  // until this frame's tiles are drawn
  t.width = width;
  t.height = height;
  t.tiles_x = (width + kTileSize - 1) / kTileSize;
  t.tiles_y = (height + kTileSize - 1) / kTileSize;
  t.stride = static_cast<std::size_t>(t.tiles_x) * kTileSize;
  const std::size_t padded = t.stride * static_cast<std::size_t>(t.tiles_y) * kTileSize;
  if (t.inv_w.size() != padded) {
    t.inv_w.assign(padded, 0.0f);
    t.ids.assign(padded, kBackgroundId);
  }
  if (channels.fragments) {
    t.fragments.resize(padded);
  } else {
    t.fragments.clear();
  }
  t.tile_written.assign(static_cast<std::size_t>(t.tiles_x) * t.tiles_y, 0);
  t.clear_inv_w = static_cast<float>(1.0 / camera.zfar);

  const int factor = channels.reduced_factor;
  // The reduction runs inside the tile tasks when every block lies in one tile, after them
  // otherwise, where it reads the visibility buffer.
  const bool reduce_in_tiles =
      (factor == 2 || factor == 4) && width % factor == 0 && height % factor == 0;
  const bool keep_visibility = channels.visibility || (factor > 1 && !reduce_in_tiles);

  SetupFrame frame;
  frame.instances = &im.instances;
  frame.vertices = &im.vertices;
  frame.mapping = mapping;
  frame.width = width;
  frame.height = height;
  frame.tiles_x = t.tiles_x;
  frame.tiles_y = t.tiles_y;
  frame.attributes = channels.normals || channels.materials || channels.visibility ||
                     (channels.reduced_factor > 1 && channels.reduced_normals);
  const std::size_t triangles = stats.triangles_in;
  const std::size_t chunk_count = (triangles + kChunkTriangles - 1) / kChunkTriangles;
  im.chunks.resize(chunk_count);
  const bool with_materials = frame.attributes && channels.materials;
  im.context.pool().parallel_for(chunk_count, [&](std::size_t c, int) {
    const std::size_t first = c * kChunkTriangles;
    Chunk& chunk = im.chunks[c];
    im.kernels.setup_and_bin_chunk(frame, first, std::min(kChunkTriangles, triangles - first),
                                   chunk);
    if (frame.attributes) {
      chunk.normals.resize(chunk.setup_count);
      chunk.materials.resize(with_materials ? chunk.setup_count : 0);
      im.kernels.face_attributes(im.vertices, chunk.faces.data(), chunk.setup_count,
                                 chunk.normals.data(),
                                 with_materials ? chunk.materials.data() : nullptr);
    }
  });
  for (const Chunk& c : im.chunks) {
    if (c.bad_mesh == nullptr) continue;
    const Mesh& mesh = *c.bad_mesh;
    return Status::error("scene: mesh" +
                         (mesh.name.empty() ? std::string() : " '" + mesh.name + "'") +
                         ": vertex index " + std::to_string(c.bad_index) + " >= vertex count " +
                         std::to_string(mesh.positions.size()));
  }
  std::uint64_t ids = 0;
  for (Chunk& c : im.chunks) {
    c.first_id = static_cast<std::uint32_t>(ids);
    ids += c.setup_count;
    stats.triangles_rasterized += c.rasterized;
    stats.triangles_dropped += c.dropped;
    stats.triangles_culled += c.culled;
  }
  // Gathers index with signed 32-bit lanes.
  if (ids >= 0x7FFFFFFFu) {
    return Status::error("scene: more than 2^31 triangle pieces survive clipping");
  }
  // Attributes become dense planes indexed by global id, for the resolve, unless the tiles store
  // the normal codes themselves.
  FlatAttributes& fa = im.attributes;
  fa.payload_is_normal =
      frame.attributes && !with_materials && !keep_visibility && !channels.fragments;
  const bool flat = frame.attributes && !fa.payload_is_normal;
  fa.normals.resize(flat ? ids : 0);
  fa.materials.resize(with_materials ? ids : 0);
  if (flat) {
    for (const Chunk& c : im.chunks) {
      std::copy(c.normals.begin(), c.normals.end(), fa.normals.begin() + c.first_id);
      if (with_materials) {
        std::copy(c.materials.begin(), c.materials.end(), fa.materials.begin() + c.first_id);
      }
    }
  }
  stats.bin_ms = elapsed_ms(start);

  start = std::chrono::steady_clock::now();
  ResolveOutputs outputs = im.prepare_outputs(channels, out);
  ReducedOutputs reduced_outputs;
  if (factor > 1) {
    reduced_outputs =
        im.prepare_reduced(factor, channels.reduced_normals, *reduced, im.reduced_columns);
    if (reduce_in_tiles) outputs.reduced = &reduced_outputs;
  }
  outputs.keep_visibility = keep_visibility;
  // Depth is streamed unless the caller's next pass gathers it where that pass was measured
  // faster from cache: HBAO at 1080p took 2.2-3.1 ms longer reading streamed depth on a Sapphire
  // Rapids (fourth and seventh sessions), against no change on a Zen 5, whose raster it saves
  // 0.3-0.4 ms (tenth; benchmarks/NOTES.md).
  outputs.stream_depth = !(channels.depth_read_next && cpu_is_intel());
  im.visibility_kept = outputs.keep_visibility || channels.fragments;
  stats.resolve_ms = elapsed_ms(start);

  start = std::chrono::steady_clock::now();
  // Tile columns of one row are adjacent in memory; dynamic scheduling balances busy tiles. Each
  // tile is resolved into `out` as soon as it is rasterized, while it is still in cache.
  im.tile_scratch.resize(static_cast<std::size_t>(im.context.threads()));
  for (TileScratch& s : im.tile_scratch) s.pieces = s.pieces_hidden = s.tiles_nearest_first = 0;
  im.context.pool().parallel_for(t.tile_written.size(), [&](std::size_t tile, int worker) {
    const int tx = static_cast<int>(tile % t.tiles_x), ty = static_cast<int>(tile / t.tiles_x);
    (channels.fragments ? im.kernels.raster_tile_counting : im.kernels.raster_tile)(
        im.chunks, tx, ty, t, im.tile_scratch[static_cast<std::size_t>(worker)], im.attributes,
        outputs);
    if (channels.fragments) im.resolve_fragments(tx, ty, out.fragments.data());
  });
  if (factor > 1 && !reduce_in_tiles) im.reduce_after_tiles(reduced_outputs);
  stats.raster_ms = elapsed_ms(start);
  for (const TileScratch& s : im.tile_scratch) {
    stats.tile_pieces += s.pieces;
    stats.tile_pieces_hidden += s.pieces_hidden;
    stats.tiles_nearest_first += s.tiles_nearest_first;
  }
  return {};
}

}  // namespace softao
