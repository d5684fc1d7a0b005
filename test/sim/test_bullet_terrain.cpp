// The camera's terrain (Terrain::height) and the wheels' terrain (Bullet's heightfield) must be the
// same surface, triangle split included.
#include <gtest/gtest.h>

#include <cmath>

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>

#include "trav_costmap/sim/world.hpp"

using trav_costmap::sim::Terrain;

TEST(SimWorld, TerrainMatchesBulletHeightfield) {
  Terrain t(21, 21, 0.1, -1.0, -1.0);
  unsigned s = 1;
  for (int j = 0; j < 21; ++j)
    for (int i = 0; i < 21; ++i) {
      s = s * 1103515245u + 12345u;
      t.at(i, j) = float((s >> 16) % 1000) / 1000.0f * 0.3f;
    }
  t.finalize();
  btDefaultCollisionConfiguration cc;
  btCollisionDispatcher dispatcher(&cc);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &cc);
  btHeightfieldTerrainShape hf(21, 21, t.heights().data(), t.minHeight(), t.maxHeight(), 2, false);
  hf.setLocalScaling(btVector3(0.1f, 0.1f, 1.0f));
  hf.buildAccelerator();
  btTransform tr;
  tr.setIdentity();
  tr.setOrigin(btVector3(0, 0, 0.5f * (t.minHeight() + t.maxHeight())));  // as Simulator places it
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, &hf);
  btRigidBody body(info);
  body.setWorldTransform(tr);
  world.addRigidBody(&body);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    s = s * 1103515245u + 12345u;
    const float x = -0.95f + 1.9f * float((s >> 16) % 10000) / 10000.0f;
    s = s * 1103515245u + 12345u;
    const float y = -0.95f + 1.9f * float((s >> 16) % 10000) / 10000.0f;
    const btVector3 a(x, y, 2), b(x, y, -2);
    btCollisionWorld::ClosestRayResultCallback cb(a, b);
    world.rayTest(a, b, cb);
    ASSERT_TRUE(cb.hasHit());
    ++hits;
    EXPECT_NEAR(cb.m_hitPointWorld.z(), t.height(x, y), 1e-4) << x << ", " << y;
  }
  EXPECT_EQ(hits, 2000);
  world.removeRigidBody(&body);
}
