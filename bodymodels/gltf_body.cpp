#include "bodymodels/gltf_body.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include <Eigen/Geometry>

#include "bodymodels/internal/tinygltf.h"
#include "core/config.h"
#include "core/error.h"

namespace posebench::bodymodels {
namespace {

namespace tinygltf = internal::gltf::tinygltf;

// Element `i` of an accessor as doubles (normalised integers mapped to [0, 1]).
std::vector<double> ReadAccessor(const tinygltf::Model& model, int index, const std::string& where,
                                 int* components) {
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size())
    throw core::Error::BadInput(where, "accessor index out of range");
  const tinygltf::Accessor& a = model.accessors[static_cast<size_t>(index)];
  if (a.bufferView < 0 || static_cast<size_t>(a.bufferView) >= model.bufferViews.size())
    throw core::Error::BadInput(where, "accessor without a buffer view");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(a.bufferView)];
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size())
    throw core::Error::BadInput(where, "buffer index out of range");
  const std::vector<unsigned char>& data = model.buffers[static_cast<size_t>(view.buffer)].data;
  const int n = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const int size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
  if (n <= 0 || size <= 0) throw core::Error::BadInput(where, "unsupported accessor type");
  const size_t stride = view.byteStride > 0 ? view.byteStride : static_cast<size_t>(n * size);
  const size_t offset = view.byteOffset + a.byteOffset;
  if (a.count > 0 && offset + (a.count - 1) * stride + static_cast<size_t>(n * size) > data.size())
    throw core::Error::BadInput(where, "accessor runs past the end of its buffer");
  std::vector<double> out(a.count * static_cast<size_t>(n));
  for (size_t i = 0; i < a.count; ++i) {
    for (int c = 0; c < n; ++c) {
      const unsigned char* p = data.data() + offset + i * stride + static_cast<size_t>(c * size);
      double value = 0.0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float f;
          std::memcpy(&f, p, 4);
          value = f;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          value = a.normalized ? p[0] / 255.0 : p[0];
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t u;
          std::memcpy(&u, p, 2);
          value = a.normalized ? u / 65535.0 : u;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          uint32_t u;
          std::memcpy(&u, p, 4);
          value = u;
          break;
        }
        default:
          throw core::Error::BadInput(where, "unsupported accessor component type");
      }
      out[i * static_cast<size_t>(n) + static_cast<size_t>(c)] = value;
    }
  }
  *components = n;
  return out;
}

Eigen::Matrix4d LocalMatrix(const tinygltf::Node& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int i = 0; i < 16; ++i)
      m(i % 4, i / 4) = node.matrix[static_cast<size_t>(i)];  // Column-major.
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3)
    t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4)
    t.rotate(
        Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
  if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  return t.matrix();
}

}  // namespace

GltfBodyOptions LoadGltfBodyConfig(const std::filesystem::path& config_path) {
  const core::ConfigNode config = core::LoadYamlConfig(config_path);
  const core::ConfigNode map = config.Child("joint_map");
  GltfBodyOptions options;
  for (int j = 0; j < kNumJoints; ++j)
    options.joint_nodes[static_cast<size_t>(j)] =
        map.Required<std::string>(std::string(JointName(j)));
  config.RejectUnknownKeys();
  return options;
}

BodyModel LoadGltfBody(const std::filesystem::path& path, const GltfBodyOptions& options) {
  const std::string where = path.string();
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  const bool binary = path.extension() == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &error, &warning, where)
                         : loader.LoadASCIIFromFile(&model, &error, &warning, where);
  if (!ok) {
    std::replace(error.begin(), error.end(), '\n', ' ');
    throw core::Error::BadInput(where, core::StrCat("cannot read glTF: ", error));
  }
  // World matrices of every node, from the scene roots down.
  std::vector<Eigen::Matrix4d> world(model.nodes.size(), Eigen::Matrix4d::Identity());
  std::vector<int> parent(model.nodes.size(), -1);
  for (size_t i = 0; i < model.nodes.size(); ++i)
    for (int c : model.nodes[i].children)
      if (c >= 0 && static_cast<size_t>(c) < model.nodes.size())
        parent[static_cast<size_t>(c)] = static_cast<int>(i);
  std::vector<bool> done(model.nodes.size(), false);
  std::function<const Eigen::Matrix4d&(size_t, int)> world_of =
      [&](size_t i, int depth) -> const Eigen::Matrix4d& {
    if (depth > 1000) throw core::Error::BadInput(where, "node hierarchy has a cycle");
    if (!done[i]) {
      const int p = parent[i];
      world[i] =
          (p < 0 ? Eigen::Matrix4d::Identity() : world_of(static_cast<size_t>(p), depth + 1)) *
          LocalMatrix(model.nodes[i]);
      done[i] = true;
    }
    return world[i];
  };
  int mesh_node = -1;
  for (size_t i = 0; i < model.nodes.size() && mesh_node < 0; ++i)
    if (model.nodes[i].mesh >= 0 && model.nodes[i].skin >= 0) mesh_node = static_cast<int>(i);
  if (mesh_node < 0) throw core::Error::BadInput(where, "no node with both a mesh and a skin");
  const tinygltf::Node& node = model.nodes[static_cast<size_t>(mesh_node)];
  if (static_cast<size_t>(node.mesh) >= model.meshes.size() ||
      static_cast<size_t>(node.skin) >= model.skins.size())
    throw core::Error::BadInput(where, "mesh or skin index out of range");
  const tinygltf::Skin& skin = model.skins[static_cast<size_t>(node.skin)];
  auto node_name = [&](int i) {
    const std::string& name = model.nodes[static_cast<size_t>(i)].name;
    return name.empty() ? core::StrCat("node", i) : name;
  };
  // Canonical joint of each node named in the map (the lowest canonical index when several share
  // a node), and its bind position.
  std::vector<int> canonical(model.nodes.size(), -1);
  for (int j = kNumJoints - 1; j >= 0; --j) {
    const std::string& wanted = options.joint_nodes[static_cast<size_t>(j)];
    int found = -1;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (node_name(static_cast<int>(i)) == wanted) found = static_cast<int>(i);
    if (found < 0)
      throw core::Error::BadInput(core::StrCat("joint_map.", JointName(j)),
                                  core::StrCat("no node named '", wanted, "' in ", where));
    canonical[static_cast<size_t>(found)] = j;
  }
  std::vector<Eigen::Matrix4d> inverse_bind(skin.joints.size(), Eigen::Matrix4d::Identity());
  if (skin.inverseBindMatrices >= 0) {
    int components = 0;
    const auto m = ReadAccessor(model, skin.inverseBindMatrices, where, &components);
    if (components != 16 || m.size() != 16 * skin.joints.size())
      throw core::Error::BadInput(where, "inverseBindMatrices do not match the skin's joints");
    for (size_t k = 0; k < skin.joints.size(); ++k)
      for (int i = 0; i < 16; ++i)
        inverse_bind[k](i % 4, i / 4) = m[16 * k + static_cast<size_t>(i)];
  }
  BodyModel body;
  body.name = path.stem().string();
  Rig& rig = body.rig;
  for (int j = 0; j < kNumJoints; ++j) {
    int n = -1;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (node_name(static_cast<int>(i)) == options.joint_nodes[static_cast<size_t>(j)])
        n = static_cast<int>(i);
    Eigen::Vector3d p = world_of(static_cast<size_t>(n), 0).block<3, 1>(0, 3);
    for (size_t k = 0; k < skin.joints.size(); ++k)
      if (skin.joints[k] == n) p = inverse_bind[k].inverse().block<3, 1>(0, 3);
    rig.joints_m[static_cast<size_t>(j)] = p.cast<float>();
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const auto sj = static_cast<size_t>(j);
    const int p = JointParent(j);
    rig.tips_m[sj] =
        NumChildren(j) == 0 && p >= 0
            ? Eigen::Vector3f(rig.joints_m[sj] +
                              0.5f * (rig.joints_m[sj] - rig.joints_m[static_cast<size_t>(p)]))
            : rig.joints_m[sj];
  }
  // Canonical joint of each skin joint: its own, or its nearest mapped ancestor's (else the root).
  std::vector<int> skin_to_canonical(skin.joints.size(), Index(Joint::kHipCenter));
  for (size_t k = 0; k < skin.joints.size(); ++k) {
    int n = skin.joints[k];
    for (int depth = 0; n >= 0 && depth < 1000; ++depth, n = parent[static_cast<size_t>(n)])
      if (canonical[static_cast<size_t>(n)] >= 0) {
        skin_to_canonical[k] = canonical[static_cast<size_t>(n)];
        break;
      }
  }
  const Eigen::Matrix4d mesh_world = world_of(static_cast<size_t>(mesh_node), 0);
  core::TriangleMesh& mesh = body.rest_mesh;
  for (const tinygltf::Primitive& primitive :
       model.meshes[static_cast<size_t>(node.mesh)].primitives) {
    if (primitive.mode != TINYGLTF_MODE_TRIANGLES) continue;
    const auto attribute = [&](const char* name) {
      const auto it = primitive.attributes.find(name);
      if (it == primitive.attributes.end())
        throw core::Error::BadInput(where, core::StrCat("primitive without ", name));
      return it->second;
    };
    int pc = 0, jc = 0, wc = 0;
    const auto positions = ReadAccessor(model, attribute("POSITION"), where, &pc);
    const auto joints = ReadAccessor(model, attribute("JOINTS_0"), where, &jc);
    const auto weights = ReadAccessor(model, attribute("WEIGHTS_0"), where, &wc);
    const size_t count = positions.size() / 3;
    if (pc != 3 || jc != 4 || wc != 4 || joints.size() != 4 * count || weights.size() != 4 * count)
      throw core::Error::BadInput(where, "POSITION, JOINTS_0 and WEIGHTS_0 do not match");
    const auto base = static_cast<uint32_t>(mesh.positions.size());
    for (size_t v = 0; v < count; ++v) {
      const Eigen::Vector4d p(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2], 1.0);
      mesh.positions.push_back((mesh_world * p).head<3>().cast<float>());
      std::array<double, kNumJoints> w{};
      for (int k = 0; k < 4; ++k) {
        const auto joint = static_cast<size_t>(joints[4 * v + static_cast<size_t>(k)]);
        if (joint >= skin.joints.size())
          throw core::Error::BadInput(where, "JOINTS_0 out of range");
        w[static_cast<size_t>(skin_to_canonical[joint])] +=
            std::max(0.0, weights[4 * v + static_cast<size_t>(k)]);
      }
      std::array<int, kNumJoints> order;
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return w[static_cast<size_t>(a)] > w[static_cast<size_t>(b)];
      });
      double sum = 0.0;
      for (int k = 0; k < kMaxInfluences; ++k)
        sum += w[static_cast<size_t>(order[static_cast<size_t>(k)])];
      if (!(sum > 0.0))
        throw core::Error::BadInput(where, core::StrCat("vertex ", v, " has no skin weight"));
      VertexWeights out;
      float total = 0.0f;
      for (int k = 0; k < kMaxInfluences; ++k) {
        const double x = w[static_cast<size_t>(order[static_cast<size_t>(k)])];
        out.joints[static_cast<size_t>(k)] =
            x > 0.0 ? static_cast<int16_t>(order[static_cast<size_t>(k)]) : int16_t{-1};
        out.weights[static_cast<size_t>(k)] = x > 0.0 ? static_cast<float>(x / sum) : 0.0f;
        total += out.weights[static_cast<size_t>(k)];
      }
      out.weights[0] += 1.0f - total;
      rig.weights.push_back(out);
    }
    if (primitive.indices >= 0) {
      int ic = 0;
      const auto indices = ReadAccessor(model, primitive.indices, where, &ic);
      for (size_t i = 0; i + 2 < indices.size(); i += 3) {
        const auto a = static_cast<uint32_t>(indices[i]), b = static_cast<uint32_t>(indices[i + 1]),
                   c = static_cast<uint32_t>(indices[i + 2]);
        if (a >= count || b >= count || c >= count)
          throw core::Error::BadInput(where, "index out of range");
        mesh.triangles.push_back({base + a, base + b, base + c});
      }
    } else {
      for (uint32_t i = 0; i + 2 < count; i += 3)
        mesh.triangles.push_back({base + i, base + i + 1, base + i + 2});
    }
  }
  if (mesh.triangles.empty()) throw core::Error::BadInput(where, "skinned mesh has no triangles");
  mesh.Validate(where);
  return body;
}

}  // namespace posebench::bodymodels
