#include "afford/io/mesh_loader.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <system_error>

#include "afford/io/input_limits.hpp"
#include "mesh_input.hpp"

namespace afford {
namespace fs = std::filesystem;

namespace {

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d M;
  M << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return M;
}

// Adds one aiMesh placed by T. Indices are checked: assimp is not asked to validate its scene
// (aiProcess_ValidateDataStructure is slow on large meshes), so nothing it returns is trusted.
void addMesh(const aiMesh& mesh, const Eigen::Matrix4d& T, const Vector3& scale, bool flip,
             Mesh& out, const std::function<void(const std::string&)>& refuse) {
  if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) &&
      !(mesh.mPrimitiveTypes & aiPrimitiveType_POLYGON))
    return;
  // Bounded by an int too: triangles index the vertices with ints.
  const std::uint64_t maxVertices =
      std::min<std::uint64_t>(inputLimits().maxMeshVertices, std::numeric_limits<int>::max() - 1);
  if (out.vertices.size() + std::uint64_t{mesh.mNumVertices} > maxVertices)
    refuse("holds more than " + std::to_string(maxVertices) + " vertices (once its nodes are " +
           "placed), above the limit of " + limitText(maxVertices, "AFFORD_MAX_MESH_VERTICES"));
  if (mesh.mNumVertices > 0 && !mesh.mVertices) refuse("has a mesh without vertex data");
  const std::size_t base = out.vertices.size();
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    const aiVector3D& p = mesh.mVertices[v];
    const Eigen::Vector4d h = T * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
    const Vector3 x = scale.cwiseProduct(h.head<3>());
    if (!x.allFinite())
      refuse("has a vertex that is not finite (vertex " + std::to_string(v) + ")");
    out.vertices.push_back(x);
  }
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3 || !face.mIndices) continue;  // points and lines left by assimp
    Eigen::Vector3i t;
    for (int k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= mesh.mNumVertices)
        refuse("has a face naming vertex " + std::to_string(face.mIndices[k]) + " of a mesh of " +
               std::to_string(mesh.mNumVertices) + " vertices");
      t[k] = static_cast<int>(base + face.mIndices[k]);  // < maxVertices, which fits an int
    }
    if (flip) std::swap(t[1], t[2]);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    const Vector3& a = out.vertices[t[0]];
    const Vector3 n = (out.vertices[t[1]] - a).cross(out.vertices[t[2]] - a);
    if (!(n.norm() > 0.0)) continue;  // zero area (or NaN)
    out.triangles.push_back(t);
  }
}

// The diffuse colour and opacity of a sub-mesh's material; none for assimp's default material
// (what it gives meshes of formats without materials, such as STL) or a colour that is not
// finite.
std::optional<Eigen::Vector4d> materialColour(const aiScene& scene, const aiMesh& mesh) {
  if (mesh.mMaterialIndex >= scene.mNumMaterials || !scene.mMaterials ||
      !scene.mMaterials[mesh.mMaterialIndex])
    return std::nullopt;
  const aiMaterial& material = *scene.mMaterials[mesh.mMaterialIndex];
  aiString name;
  if (material.Get(AI_MATKEY_NAME, name) == AI_SUCCESS &&
      std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME)
    return std::nullopt;
  aiColor4D diffuse;
  if (material.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) != AI_SUCCESS) return std::nullopt;
  float opacity = 1.0f;
  if (material.Get(AI_MATKEY_OPACITY, opacity) != AI_SUCCESS) opacity = 1.0f;
  Eigen::Vector4d rgba(diffuse.r, diffuse.g, diffuse.b, std::min(diffuse.a, opacity));
  if (!rgba.allFinite()) return std::nullopt;
  // An opacity of 0 is how several exporters write "not set": drawn invisible it would hide
  // the whole part.
  if (rgba[3] <= 0.0) rgba[3] = 1.0;
  return rgba.cwiseMax(0.0).cwiseMin(1.0);
}

// The node tree, walked with an explicit stack (its depth comes from the file).
void flatten(const aiScene& scene, const Eigen::Matrix4d& post, const Vector3& scale, bool flip,
             Mesh& out, const std::function<void(const std::string&)>& refuse) {
  struct Visit {
    const aiNode* node;
    Eigen::Matrix4d parent;
    std::size_t depth;
  };
  const std::size_t maxDepth = inputLimits().maxMeshDepth;
  std::vector<Visit> stack{{scene.mRootNode, Eigen::Matrix4d::Identity(), 1}};
  while (!stack.empty()) {
    const Visit visit = stack.back();
    stack.pop_back();
    const aiNode& node = *visit.node;
    if (visit.depth > maxDepth)
      refuse("has nodes nested deeper than the limit of " +
             limitText(maxDepth, "AFFORD_MAX_MESH_DEPTH"));
    const Eigen::Matrix4d M = visit.parent * toEigen(node.mTransformation);
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      if (node.mMeshes[k] >= scene.mNumMeshes || !scene.mMeshes[node.mMeshes[k]])
        refuse("has a node naming mesh " + std::to_string(node.mMeshes[k]) + " of " +
               std::to_string(scene.mNumMeshes));
      const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
      const int first = static_cast<int>(out.triangles.size());
      addMesh(mesh, post * M, scale, flip, out, refuse);
      const int count = static_cast<int>(out.triangles.size()) - first;
      if (count > 0)
        if (const auto rgba = materialColour(scene, mesh)) {
          if (!out.colours.empty() && out.colours.back().rgba == *rgba &&
              out.colours.back().firstTriangle + out.colours.back().triangleCount == first)
            out.colours.back().triangleCount += count;
          else
            out.colours.push_back({first, count, *rgba});
        }
    }
    // Reversed so that children are visited in file order.
    for (unsigned c = node.mNumChildren; c-- > 0;)
      if (node.mChildren[c]) stack.push_back({node.mChildren[c], M, visit.depth + 1});
  }
}

// Checks and imports the bytes of one mesh; `name` names it in messages, `identity` becomes
// Mesh::source; `allowFiles` lets assimp read the files the mesh names (next to `name`).
std::shared_ptr<const Mesh> importMesh(const std::string& bytes, const std::string& name,
                                       const std::string& identity, bool allowFiles,
                                       const Vector3& scale, const MeshLoadOptions& options,
                                       const SourceLocation& where) {
  SourceLocation at = where;
  if (at.file.empty()) at.file = name;
  const auto refuse = [&](const std::string& message) {
    throw ImportError(at, "mesh file '" + name + "' " + message);
  };
  if (!scale.allFinite() || scale.cwiseAbs().minCoeff() == 0.0)
    throw ImportError(at, "mesh scale of '" + name + "' must be finite and non-zero on every axis");
  if (bytes.empty()) throw ImportError(at, "mesh '" + name + "' is empty (0 bytes)");
  const std::string extension = io::meshExtension(name);
  io::checkMeshBytes(bytes, name, extension, where);

  Assimp::Importer importer;
  importer.SetIOHandler(new io::CheckedIOSystem(name, bytes, allowFiles));  // owned by importer
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION,
                           !options.honourColladaUpAxis);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_SortByPType | aiProcess_FindDegenerates;
  const aiScene* scene = importer.ReadFile(name, flags);
  if (!scene || !scene->mRootNode)
    refuse(std::string("cannot be read: ") + importer.GetErrorString());

  // assimp made the COLLADA scene Y-up when asked to honour its up axis: map Y-up onto Z-up.
  Eigen::Matrix4d post = Eigen::Matrix4d::Identity();
  if (extension == "dae" && options.honourColladaUpAxis) {
    post.topLeftCorner<3, 3>() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  }
  auto mesh = std::make_shared<Mesh>();
  mesh->source = identity;
  const bool flip = scale.prod() < 0.0;
  flatten(*scene, post, scale, flip, *mesh, refuse);
  if (mesh->triangles.empty()) refuse("holds no triangle (only points, lines or degenerate faces)");
  return mesh;
}

}  // namespace

std::shared_ptr<const Mesh> loadMesh(const fs::path& file, const Vector3& scale,
                                     const MeshLoadOptions& options, const SourceLocation& where) {
  const std::string name = file.string();
  const std::string bytes = readInputFile(file, "mesh", where);
  std::error_code ec;
  return importMesh(bytes, name, fs::absolute(file, ec).lexically_normal().string(), true, scale,
                    options, where);
}

std::shared_ptr<const Mesh> loadMeshFromMemory(const std::string& bytes, const std::string& name,
                                               const Vector3& scale, const MeshLoadOptions& options,
                                               const SourceLocation& where) {
  return importMesh(bytes, name, name, false, scale, options, where);
}

std::shared_ptr<const Mesh> MeshCache::load(const fs::path& file, const Vector3& scale,
                                            const MeshLoadOptions& options,
                                            const SourceLocation& where) {
  std::error_code ec;
  const std::string key = fs::absolute(file, ec).lexically_normal().string();
  const Key k{key, scale.x(), scale.y(), scale.z(), options.honourColladaUpAxis};
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = meshes_.find(k); it != meshes_.end()) return it->second;
  auto mesh = loadMesh(file, scale, options, where);
  meshes_.emplace(k, mesh);
  return mesh;
}

std::size_t MeshCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return meshes_.size();
}

void MeshCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  meshes_.clear();
}

}  // namespace afford
