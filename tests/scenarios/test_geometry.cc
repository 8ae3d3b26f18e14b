// Point-to-geom distances (scenarios/src/scene/geometry.cc): closed-form values for the primitives,
// lower bounds where the shape is approximated, mesh geoms measured as their vertex box (so a
// robot with mesh collision geoms is seen by the safety rules), and unsupported types refused.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>

#include "motron/error.h"
#include "motron/scenarios/scene/geometry.h"
#include "test_util.h"

namespace motron::scenarios {
namespace {

struct Model {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  ~Model() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

// MuJoCo 2.2.2 loads only from files: the text goes through a scratch file.
std::unique_ptr<Model> compile(const std::string& name, const std::string& xml) {
  const std::string path = test::scratch_dir(name) + "/model.xml";
  std::ofstream(path) << xml;
  char err[1000] = "";
  auto out = std::make_unique<Model>();
  out->m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  if (!out->m) throw std::runtime_error(path + ": " + err);
  out->d = mj_makeData(out->m);
  mj_forward(out->m, out->d);
  return out;
}

int geom(const Model& x, const char* name) {
  const int g = mj_name2id(x.m, mjOBJ_GEOM, name);
  if (g < 0) throw std::runtime_error(std::string("no geom ") + name);
  return g;
}

double dist(const Model& x, const char* name, const Vec3d& p) {
  return point_geom_distance(x.m, x.d, geom(x, name), p);
}

// The 8 corners of [x0,x1] x [y0,y1] x [z0,z1] as an MJCF vertex list.
std::string corners(double x0, double x1, double y0, double y1, double z0, double z1) {
  std::string s;
  for (double x : {x0, x1})
    for (double y : {y0, y1})
      for (double z : {z0, z1})
        s += std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + " ";
  return s;
}

TEST(PointGeomDistance, PrimitivesClosedForm) {
  const auto x = compile("geometry_primitives", R"(<mujoco><worldbody>
    <geom name="sphere" type="sphere" pos="0 0 0" size="0.1"/>
    <geom name="capsule" type="capsule" pos="1 0 0" size="0.05 0.2"/>
    <geom name="box" type="box" pos="0 1 0" size="0.1 0.2 0.3"/>
    <geom name="turned" type="box" pos="0 3 0" euler="0 0 90" size="0.1 0.2 0.3"/>
  </worldbody></mujoco>)");
  EXPECT_NEAR(dist(*x, "sphere", {0.3, 0, 0}), 0.2, 1e-12);
  EXPECT_NEAR(dist(*x, "sphere", {0, 0.04, 0}), -0.06, 1e-12);
  // Capsule along its z: beside the segment, beyond its end, inside.
  EXPECT_NEAR(dist(*x, "capsule", {1.25, 0, 0.1}), 0.2, 1e-12);
  EXPECT_NEAR(dist(*x, "capsule", {1, 0, 0.5}), 0.25, 1e-12);
  EXPECT_NEAR(dist(*x, "capsule", {1.01, 0, -0.2}), -0.04, 1e-12);
  // Box: face, edge, corner, inside (nearest face 0.1 away).
  EXPECT_NEAR(dist(*x, "box", {0.4, 1, 0}), 0.3, 1e-12);
  EXPECT_NEAR(dist(*x, "box", {0.4, 1.6, 0}), 0.5, 1e-12);
  EXPECT_NEAR(dist(*x, "box", {0.2, 1.3, 0.5}), std::sqrt(0.01 + 0.01 + 0.04), 1e-12);
  EXPECT_NEAR(dist(*x, "box", {0, 1.05, 0}), -0.1, 1e-12);
  // Rotated 90 degrees about z: the box's 0.2 half-length now lies along world x.
  EXPECT_NEAR(dist(*x, "turned", {0.5, 3, 0}), 0.3, 1e-9);
  EXPECT_NEAR(dist(*x, "turned", {0, 3.5, 0}), 0.4, 1e-9);
}

TEST(PointGeomDistance, ApproximatedShapesAreLowerBounds) {
  const auto x = compile("geometry_bounds", R"(<mujoco><worldbody>
    <geom name="cylinder" type="cylinder" pos="0 0 0" size="0.1 0.2"/>
    <geom name="ellipsoid" type="ellipsoid" pos="2 0 0" size="0.1 0.2 0.4"/>
  </worldbody></mujoco>)");
  // Off the rim of the cylinder: true distance to the rim circle's corner, the capsule's is less.
  const Vec3d rim(0.3, 0, 0.4);
  const double true_rim = std::hypot(0.2, 0.2);
  EXPECT_LT(dist(*x, "cylinder", rim), true_rim);
  EXPECT_NEAR(dist(*x, "cylinder", rim), std::hypot(0.3, 0.2) - 0.1, 1e-12);
  // Beside the cylinder's side the capsule is exact.
  EXPECT_NEAR(dist(*x, "cylinder", {0.3, 0, 0.1}), 0.2, 1e-12);
  // Ellipsoid as its bounding sphere (radius 0.4): along x the true distance is 0.4.
  EXPECT_NEAR(dist(*x, "ellipsoid", {2.5, 0, 0}), 0.1, 1e-12);
  EXPECT_LT(dist(*x, "ellipsoid", {2.5, 0, 0}), 0.4);
}

// A box-shaped mesh, its vertices off-centre in its body (MuJoCo recentres them at compile time),
// in a rotated body, against a box geom placed where the mesh is: the same distances, outside
// and inside.
TEST(PointGeomDistance, BoxMeshMatchesTheBox) {
  const std::string xml = R"(<mujoco>
    <asset><mesh name="slab" vertex=")" +
                          corners(0.1, 0.5, -0.1, 0.1, 0.2, 0.26) + R"("/></asset>
    <worldbody>
      <body pos="1 2 0.5" euler="0.3 -0.2 0.5">
        <geom name="mesh" type="mesh" mesh="slab" mass="1"/>
        <geom name="box" type="box" pos="0.3 0 0.23" size="0.2 0.1 0.03" contype="0"
              conaffinity="0" mass="1"/>
      </body>
    </worldbody></mujoco>)";
  const auto x = compile("geometry_mesh_box", xml);
  ASSERT_EQ(x->m->geom_type[geom(*x, "mesh")], mjGEOM_MESH);
  int outside = 0, inside = 0;
  for (double a = -0.6; a <= 0.61; a += 0.1)
    for (double b = -0.3; b <= 0.31; b += 0.1)
      for (double c = -0.2; c <= 0.21; c += 0.05) {
        // Points around the box centre in world coordinates.
        const Vec3d centre(x->d->geom_xpos[3 * geom(*x, "box")],
                           x->d->geom_xpos[3 * geom(*x, "box") + 1],
                           x->d->geom_xpos[3 * geom(*x, "box") + 2]);
        const Vec3d p = centre + Vec3d(a, b, c);
        const double want = dist(*x, "box", p);
        EXPECT_NEAR(dist(*x, "mesh", p), want, 2e-6) << p.transpose();
        (want < 0 ? inside : outside)++;
      }
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 100);
  // One hand-computed value: 0.1 m beyond the box's far x face along the body's x axis.
  const mjtNum* R = x->d->xmat + 9 * 1;  // body 1's rotation, row-major
  const Vec3d ax(R[0], R[3], R[6]);
  const Vec3d body(x->d->xpos[3], x->d->xpos[4], x->d->xpos[5]);
  const Vec3d az(R[2], R[5], R[8]);
  EXPECT_NEAR(dist(*x, "mesh", body + 0.6 * ax + 0.23 * az), 0.1, 2e-6);
}

// A tetrahedron: the vertex box is a lower bound on the distance to the true shape. (MuJoCo
// turns the vertices to the mesh's principal axes, so the box is not the unit cube here; only
// the bound and the sign are asserted.)
TEST(PointGeomDistance, MeshIsALowerBound) {
  const auto x = compile("geometry_mesh_tetra", R"(<mujoco>
    <asset><mesh name="tetra" vertex="0 0 0  1 0 0  0 1 0  0 0 1"/></asset>
    <worldbody><geom name="tetra" type="mesh" mesh="tetra" mass="1"/></worldbody></mujoco>)");
  struct Case {
    Vec3d p;
    double true_distance;
  };
  for (const Case& c : {Case{{2, 2, 2}, 5 / std::sqrt(3.0)},         // to the face x + y + z = 1
                        Case{{-1, 0, 0}, 1.0},                       // to the vertex at the origin
                        Case{{-0.5, -0.5, 0.5}, std::sqrt(0.5)}}) {  // to the edge along z
    const double got = dist(*x, "tetra", c.p);
    EXPECT_GT(got, 0) << c.p.transpose();
    EXPECT_LE(got, c.true_distance + 1e-6) << c.p.transpose();
  }
  EXPECT_LT(dist(*x, "tetra", {0.2, 0.2, 0.2}), 0);  // inside
  Vec3d lo, hi;
  mesh_geom_box(x->m, geom(*x, "tetra"), &lo, &hi);
  EXPECT_TRUE((hi - lo).minCoeff() > 0.3 && (hi - lo).maxCoeff() < 1.5) << (hi - lo).transpose();
}

TEST(PointGeomDistance, UnsupportedTypesAreRefusedByName) {
  const auto x = compile("geometry_plane", R"(<mujoco><worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/></worldbody></mujoco>)");
  try {
    dist(*x, "floor", {0, 0, 1});
    FAIL() << "a plane was measured";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'floor'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mesh_geom_box(x->m, geom(*x, "floor"), nullptr, nullptr), Error);
}

}  // namespace
}  // namespace motron::scenarios
