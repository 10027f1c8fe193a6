#include "methods/canonical_body.h"

#include <map>
#include <mutex>

#include <nanoflann.hpp>

#include "bodymodels/body_model.h"
#include "bodymodels/cache.h"
#include "bodymodels/capsule_body.h"
#include "bodymodels/parts.h"
#include "core/error.h"
#include "core/json.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

struct VertexCloud {
  const std::vector<Eigen::Vector3f>* points;
  size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(size_t index, size_t dim) const {
    return (*points)[index][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, VertexCloud>,
                                                   VertexCloud, 3, uint32_t>;

std::string EncodeTable(const metrics::GeodesicTable& table, uint64_t key) {
  bodymodels::ByteWriter w;
  w.PutBytes("PBGTAB", 6);
  w.Put(kGeodesicTableVersion);
  w.Put(key);
  w.Put(table.num_points);
  w.PutBytes(table.distances_m.data(), table.distances_m.size() * sizeof(float));
  return w.bytes();
}

bool DecodeTable(const std::string& bytes, uint64_t key, metrics::GeodesicTable& table) {
  bodymodels::ByteReader r(bytes);
  char magic[6];
  uint64_t version = 0, stored_key = 0;
  int64_t n = 0;
  if (!r.GetBytes(magic, 6) || std::string_view(magic, 6) != "PBGTAB" || !r.Get(version) ||
      version != kGeodesicTableVersion || !r.Get(stored_key) || stored_key != key || !r.Get(n) ||
      n <= 0 || n > 100000)
    return false;
  table.num_points = n;
  table.distances_m.resize(static_cast<size_t>(n * n));
  return r.GetBytes(table.distances_m.data(), table.distances_m.size() * sizeof(float)) &&
         r.AtEnd();
}

}  // namespace

struct CanonicalBody::Index {
  VertexCloud cloud;
  KdTree tree;
  explicit Index(const std::vector<Eigen::Vector3f>& points)
      : cloud{&points}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    tree.buildIndex();
  }
};

CanonicalBody::~CanonicalBody() = default;

metrics::GeodesicTable BuildGeodesicTable(const core::TriangleMesh& mesh,
                                          const bodymodels::GeodesicKernel& kernel) {
  const bodymodels::MeshGraph graph = bodymodels::BuildMeshGraph(mesh);
  metrics::GeodesicTable table;
  const auto n = static_cast<int64_t>(kernel.num_points());
  table.num_points = n;
  table.distances_m.resize(static_cast<size_t>(n * n));
  core::ParallelFor(0, n, 8, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const std::vector<double> d =
          bodymodels::GeodesicDistances(graph, kernel.point_vertices[static_cast<size_t>(i)]);
      float* row = table.distances_m.data() + i * n;
      for (int64_t j = 0; j < n; ++j)
        row[j] = static_cast<float>(d[kernel.point_vertices[static_cast<size_t>(j)]]);
    }
  });
  // Dijkstra distances are symmetric up to the order of additions; make the table exactly so.
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = i + 1; j < n; ++j) {
      float& a = table.distances_m[static_cast<size_t>(i * n + j)];
      float& b = table.distances_m[static_cast<size_t>(j * n + i)];
      a = b = std::min(a, b);
    }
  return table;
}

std::shared_ptr<const CanonicalBody> CanonicalBody::Load(const std::string& body_name,
                                                         int num_points) {
  static std::mutex mutex;
  static std::map<std::pair<std::string, int>, std::shared_ptr<const CanonicalBody>> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_pair(body_name, num_points);
  if (const auto it = loaded.find(key); it != loaded.end()) return it->second;
  if (body_name != "makehuman" && body_name != "capsule")
    throw core::Error::BadInput(
        "body", core::StrCat("unknown body '", body_name, "' (known: makehuman, capsule)"));
  auto body = std::shared_ptr<CanonicalBody>(new CanonicalBody());
  const bodymodels::BodyModel model =
      body_name == "capsule" ? bodymodels::MakeCapsuleBody() : bodymodels::LoadMakeHumanBody();
  body->name_ = model.name;
  body->rest_mesh_ = model.rest_mesh;
  body->vertex_parts_ = bodymodels::LabelBodyParts(model.rest_mesh, model.rig);
  bodymodels::GeodesicKernelOptions options;
  options.num_points = num_points;
  body->kernel_ =
      bodymodels::LoadOrBuildGeodesicKernel(model.rest_mesh, model.name, options, false);
  const uint64_t table_key =
      bodymodels::HashBytes(core::StrCat("geodesic table ", kGeodesicTableVersion, " ",
                                         bodymodels::GeodesicKernelKey(model.rest_mesh, options)));
  const std::filesystem::path cache_file =
      bodymodels::CacheDirectory() / core::StrCat("geodesic_table_", model.name, "_", num_points,
                                                  "_", core::StrCat(std::hex, table_key), ".bin");
  bool from_cache = false;
  if (const auto bytes = bodymodels::ReadCacheFile(cache_file); bytes.has_value())
    from_cache = DecodeTable(*bytes, table_key, body->table_);
  if (!from_cache) {
    body->table_ = BuildGeodesicTable(model.rest_mesh, body->kernel_);
    bodymodels::WriteCacheFile(cache_file, EncodeTable(body->table_, table_key));
    core::LogInfo("geodesic table of ", num_points, " points on ", model.name, " built -> ",
                  cache_file.string());
  }
  body->index_ = std::make_unique<Index>(body->rest_mesh_.positions);
  loaded[key] = body;
  return body;
}

std::shared_ptr<const CanonicalBody> CanonicalBody::ForDataset(
    const std::filesystem::path& dataset_dir) {
  const std::filesystem::path file = dataset_dir / scenes::kHumanDatasetJson;
  const core::Json json = core::ReadJsonFile(file);
  const std::string where = file.string();
  if (!json.is_object() || !json.contains("body") || !json["body"].is_string())
    throw core::Error::BadInput(where, "needs a string \"body\"");
  const int points =
      json.contains("discretisation_points") && json["discretisation_points"].is_number_integer()
          ? json["discretisation_points"].get<int>()
          : 0;
  if (points <= 0)
    throw core::Error::BadInput(
        where,
        "the dataset has no correspondences (generate it with output.correspondences: true)");
  std::shared_ptr<const CanonicalBody> body;
  try {
    body = Load(json["body"].get<std::string>(), points);
  } catch (const core::Error& e) {
    throw core::Error::BadInput(where, e.what());
  }
  if (json.contains("body_vertices") && json["body_vertices"].is_number_integer() &&
      json["body_vertices"].get<size_t>() != body->num_vertices())
    throw core::Error::BadInput(
        where, core::StrCat("body_vertices ", json["body_vertices"].get<size_t>(), " but the ",
                            body->name(), " body has ", body->num_vertices()));
  return body;
}

uint32_t CanonicalBody::NearestVertex(const Eigen::Vector3f& canonical_m) const {
  uint32_t index = 0;
  float distance_sq = 0.0f;
  index_->tree.knnSearch(canonical_m.data(), 1, &index, &distance_sq);
  return index;
}

}  // namespace posebench::methods
