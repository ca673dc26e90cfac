// Collision meshes with assimp (Debian libassimp-dev): STL (ASCII, binary), COLLADA, OBJ and
// whatever else assimp reads. Every mesh of the node tree, in the root node's frame.
// COLLADA's <up_axis> is ignored (assimp would rotate Y_UP files into its own convention; URDF
// tools such as RViz and MoveIt's geometric_shapes read the vertices as they are); its <unit> is
// applied by assimp through the root transform.
#include <cmath>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "sca/errors.hpp"
#include "sca/mesh.hpp"

namespace sca {
namespace {

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& X_parent, const std::string& file,
             const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 X = X_parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const auto base = static_cast<std::int32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      const Eigen::Vector3d q = Eigen::Vector3d(p.x, p.y, p.z).cwiseProduct(scale);
      if (!q.allFinite())
        throw ModelError(file + ": mesh '" + mesh.mName.C_Str() + "': vertex " + std::to_string(v) + " is not finite");
      out.vertices.push_back(q);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines (after triangulation) carry no surface
      out.triangles.push_back({base + static_cast<std::int32_t>(face.mIndices[0]), base + static_cast<std::int32_t>(face.mIndices[1]),
                               base + static_cast<std::int32_t>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], X, file, scale, out);
}

}  // namespace

TriangleMesh loadCollisionMesh(const std::filesystem::path& path, const Eigen::Vector3d& scale) {
  const std::string file = path.string();
  if (!scale.allFinite()) throw ModelError(file + ": mesh scale is not finite");
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode)
    throw ModelError(file + ": cannot read the mesh: " + std::string(importer.GetErrorString()));
  TriangleMesh mesh;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), file, scale, mesh);
  if (mesh.triangles.empty()) throw ModelError(file + ": the mesh has no triangles");
  return mesh;
}

}  // namespace sca
