#include "afford/io/mesh_loader.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <system_error>

namespace afford {
namespace fs = std::filesystem;

namespace {

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d M;
  M << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return M;
}

void flatten(const aiScene* scene, const aiNode* node, const Eigen::Matrix4d& parent,
             const Eigen::Matrix4d& post, const Vector3& scale, bool flip, Mesh& out) {
  const Eigen::Matrix4d M = parent * toEigen(node->mTransformation);
  const Eigen::Matrix4d T = post * M;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[k]];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) &&
        !(mesh->mPrimitiveTypes & aiPrimitiveType_POLYGON))
      continue;
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      const Eigen::Vector4d h = T * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
      out.vertices.push_back(scale.cwiseProduct(h.head<3>()));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the importer
      Eigen::Vector3i t(base + static_cast<int>(face.mIndices[0]),
                        base + static_cast<int>(face.mIndices[1]),
                        base + static_cast<int>(face.mIndices[2]));
      if (flip) std::swap(t[1], t[2]);
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      const Vector3& a = out.vertices[t[0]];
      const Vector3 n = (out.vertices[t[1]] - a).cross(out.vertices[t[2]] - a);
      if (!(n.norm() > 0.0)) continue;  // zero area (or NaN)
      out.triangles.push_back(t);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    flatten(scene, node->mChildren[c], M, post, scale, flip, out);
}

std::string lowerExtension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace

namespace {

// Reads one mesh through `read` (a file or a memory buffer) and converts it; `name` names it in
// messages, `identity` becomes Mesh::source.
template <class Read>
std::shared_ptr<const Mesh> importMesh(const std::string& name, const std::string& identity,
                                       bool collada, const Vector3& scale,
                                       const MeshLoadOptions& options, const SourceLocation& where,
                                       Read&& read) {
  auto fail = [&](const std::string& message) -> ImportError {
    SourceLocation at = where;
    if (at.file.empty()) at.file = name;
    return ImportError(at, message);
  };
  if (!scale.allFinite() || scale.cwiseAbs().minCoeff() == 0.0)
    throw fail("mesh scale of '" + name + "' must be finite and non-zero on every axis");
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION,
                           !options.honourColladaUpAxis);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_SortByPType | aiProcess_FindDegenerates;
  const aiScene* scene = read(importer, flags);
  if (!scene || !scene->mRootNode)
    throw fail("cannot read mesh file '" + name + "': " + importer.GetErrorString());

  // assimp made the COLLADA scene Y-up when asked to honour its up axis: map Y-up onto Z-up.
  Eigen::Matrix4d post = Eigen::Matrix4d::Identity();
  if (collada && options.honourColladaUpAxis) {
    post.topLeftCorner<3, 3>() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  }
  auto mesh = std::make_shared<Mesh>();
  mesh->source = identity;
  const bool flip = scale.prod() < 0.0;
  flatten(scene, scene->mRootNode, Eigen::Matrix4d::Identity(), post, scale, flip, *mesh);
  if (mesh->triangles.empty())
    throw fail("mesh file '" + name +
               "' holds no triangle (only points, lines or degenerate faces)");
  return mesh;
}

}  // namespace

std::shared_ptr<const Mesh> loadMesh(const fs::path& file, const Vector3& scale,
                                     const MeshLoadOptions& options, const SourceLocation& where) {
  const std::string name = file.string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    SourceLocation at = where;
    if (at.file.empty()) at.file = name;
    throw ImportError(at, "mesh file '" + name + "' " +
                              (fs::exists(file, ec) ? "is not a regular file" : "does not exist") +
                              "; check the path or the package roots");
  }
  return importMesh(
      name, fs::absolute(file, ec).lexically_normal().string(), lowerExtension(file) == ".dae",
      scale, options, where,
      [&](Assimp::Importer& importer, unsigned flags) { return importer.ReadFile(name, flags); });
}

std::shared_ptr<const Mesh> loadMeshFromMemory(const std::string& bytes, const std::string& name,
                                               const Vector3& scale, const MeshLoadOptions& options,
                                               const SourceLocation& where) {
  std::string hint = lowerExtension(fs::path(name));
  if (!hint.empty()) hint.erase(0, 1);
  if (bytes.empty()) {
    SourceLocation at = where;
    if (at.file.empty()) at.file = name;
    throw ImportError(at, "mesh '" + name + "' is empty (0 bytes)");
  }
  return importMesh(name, name, hint == "dae", scale, options, where,
                    [&](Assimp::Importer& importer, unsigned flags) {
                      return importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags,
                                                         hint.c_str());
                    });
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
