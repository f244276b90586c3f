// The coupling's geometry, through libnearbedCoupling:
//  - dividedVoidFraction::shareBelow, the share of a sphere below a plane, against the volume
//    of the sphere's slices pi (R^2 - z^2) integrated by Simpson's rule (exact for a quadratic
//    integrand), and its limits;
//  - particleLocator::findCell on a graded blockMesh mesh (cells of different sizes in every
//    direction, periodic in x and y) against OpenFOAM's own search (polyMesh::findCell) at
//    random points, with and without a seed cell, the half-open rule on the faces (a point on a
//    face between two cells belongs to the cell above it: particleLocator.H) and points outside
//    the mesh;
//  - particleExchange on that mesh (one rank): its box, the owner of a point, a ball inside the
//    box, the processor grid LIGGGHTS is given.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <fstream>
#include <random>
#include <string>

#include "fvCFD.H"
#include "dividedVoidFraction.H"
#include "particleLocator.H"
#include "particleExchange.H"

#include <mpi.h>

namespace {

// Volume below height t of the sphere of radius R centred at 0, over its volume, by Simpson's
// rule on the slices' areas (a quadratic in z: the rule is exact up to round-off)
double sliceIntegral(double t, double R)
{
  const double lo = -R, hi = std::min(t, R);
  if (hi <= lo) return 0.0;
  auto area = [R](double z) { return M_PI * (R * R - z * z); };
  const double mid = 0.5 * (lo + hi);
  const double v = (hi - lo) / 6.0 * (area(lo) + 4.0 * area(mid) + area(hi));
  return v / (4.0 / 3.0 * M_PI * R * R * R);
}

// A point in a test's message (gtest streams std types only)
std::string str(const Foam::point &p)
{
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%.9g %.9g %.9g)", p.x(), p.y(), p.z());
  return buf;
}

}  // namespace

TEST(Caps, ShareBelowAPlaneIsTheSlicesVolume)
{
  for (double R : {1e-3, 0.5, 2.0}) {
    for (int k = -12; k <= 12; ++k) {
      const double t = R * k / 10.0;
      EXPECT_NEAR(Foam::dividedVoidFraction::shareBelow(t, R), sliceIntegral(t, R), 1e-14)
          << "R " << R << " t " << t;
    }
    EXPECT_EQ(Foam::dividedVoidFraction::shareBelow(0.0, R), 0.5);
    EXPECT_EQ(Foam::dividedVoidFraction::shareBelow(-R, R), 0.0);
    EXPECT_EQ(Foam::dividedVoidFraction::shareBelow(R, R), 1.0);
    for (double t : {0.1 * R, 0.37 * R, 0.9 * R})   // the two sides of a plane make the sphere
      EXPECT_NEAR(Foam::dividedVoidFraction::shareBelow(t, R)
                  + Foam::dividedVoidFraction::shareBelow(-t, R), 1.0, 1e-15);
  }
}

class Locator : public ::testing::Test
{
 protected:
  static std::string root_;
  static Foam::Time *time_;
  static Foam::fvMesh *mesh_;

  // A case of 5 x 4 x 6 cells over 0.01 x 0.008 x 0.012 m, graded in every direction, meshed by
  // blockMesh in a folder of its own
  static void SetUpTestSuite()
  {
    const char *tmp = std::getenv("TMPDIR");
    root_ = std::string(tmp ? tmp : "/tmp") + "/nearbed_test_locator_" + std::to_string(getpid());
    const std::string sys = root_ + "/case/system";
    ASSERT_EQ(std::system(("mkdir -p " + sys + " " + root_ + "/case/constant").c_str()), 0);
    const char *header = "FoamFile { version 2.0; format ascii; class dictionary; object %s; }\n";
    auto write = [&](const std::string &path, const char *object, const std::string &body) {
      std::ofstream f(path);
      char buf[256];
      std::snprintf(buf, sizeof(buf), header, object);
      f << buf << body;
    };
    write(sys + "/controlDict", "controlDict",
          "application none; startFrom startTime; startTime 0; stopAt endTime; endTime 1;\n"
          "deltaT 1; writeControl timeStep; writeInterval 1;\n");
    write(sys + "/fvSchemes", "fvSchemes",
          "ddtSchemes {} gradSchemes {} divSchemes {} laplacianSchemes {}\n"
          "interpolationSchemes {} snGradSchemes {}\n");
    write(sys + "/fvSolution", "fvSolution", "");
    write(sys + "/blockMeshDict", "blockMeshDict",
          "vertices ((0 0 0) (0.01 0 0) (0.01 0.008 0) (0 0.008 0)\n"
          "          (0 0 0.012) (0.01 0 0.012) (0.01 0.008 0.012) (0 0.008 0.012));\n"
          "blocks (hex (0 1 2 3 4 5 6 7) (5 4 6) simpleGrading (2 0.5 3));\n"
          "boundary (walls { type wall; faces ((0 3 2 1) (4 5 6 7)); }\n"
          "  left { type cyclic; neighbourPatch right; faces ((0 4 7 3)); }\n"
          "  right { type cyclic; neighbourPatch left; faces ((1 2 6 5)); }\n"
          "  front { type cyclic; neighbourPatch back; faces ((0 1 5 4)); }\n"
          "  back { type cyclic; neighbourPatch front; faces ((3 7 6 2)); });\n");
    ASSERT_EQ(std::system(("blockMesh -case " + root_ + "/case > " + root_ + "/log.blockMesh 2>&1")
                          .c_str()), 0) << "blockMesh failed: see " << root_ << "/log.blockMesh";
    time_ = new Foam::Time(Foam::Time::controlDictName, Foam::fileName(root_), "case");
    mesh_ = new Foam::fvMesh(Foam::IOobject(Foam::fvMesh::defaultRegion, time_->timeName(),
                                            *time_, Foam::IOobject::MUST_READ));
  }

  static void TearDownTestSuite()
  {
    delete mesh_;
    delete time_;
    std::system(("rm -rf " + root_).c_str());
  }
};

std::string Locator::root_;
Foam::Time *Locator::time_ = nullptr;
Foam::fvMesh *Locator::mesh_ = nullptr;

TEST_F(Locator, FindsTheCellOpenFOAMFinds)
{
  const Foam::particleLocator locator(*mesh_);
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> x(0, 0.01), y(0, 0.008), z(0, 0.012);
  std::uniform_int_distribution<int> anyCell(0, mesh_->nCells() - 1);
  for (int k = 0; k < 2000; ++k) {
    const Foam::point p(x(gen), y(gen), z(gen));
    const Foam::label expected = mesh_->findCell(p);
    ASSERT_GE(expected, 0);
    EXPECT_EQ(locator.findCell(p, -1), expected) << str(p);
    EXPECT_EQ(locator.findCell(p, anyCell(gen)), expected) << str(p) << " from a seed";
    EXPECT_TRUE(locator.inCell(p, expected));
  }
}

TEST_F(Locator, APointOnAFaceIsInTheCellAboveIt)
{
  const Foam::particleLocator locator(*mesh_);
  const Foam::labelUList &own = mesh_->owner(), &nei = mesh_->neighbour();
  for (Foam::label f = 0; f < nei.size(); ++f) {
    const Foam::point c = mesh_->faceCentres()[f];
    const Foam::vector n = mesh_->faceAreas()[f] / Foam::mag(mesh_->faceAreas()[f]);
    // the cell on the side of +x, +y or +z (the normal's non-zero component)
    const Foam::scalar along = n.x() + n.y() + n.z();
    const Foam::label above = along > 0 ? nei[f] : own[f];
    EXPECT_EQ(locator.findCell(c, -1), above) << "face " << f;
    EXPECT_EQ(locator.findCell(c, own[f]), above) << "face " << f << " from its owner";
    EXPECT_EQ(locator.findCell(c, nei[f]), above) << "face " << f << " from its neighbour";
  }
}

TEST_F(Locator, APointOutsideIsInNoCell)
{
  const Foam::particleLocator locator(*mesh_);
  for (const Foam::point &p : {Foam::point(-1e-4, 0.004, 0.006), Foam::point(0.005, 0.0081, 0.006),
                               Foam::point(0.005, 0.004, 0.0121)}) {
    EXPECT_EQ(locator.findCell(p, -1), -1) << str(p);
    EXPECT_EQ(locator.findCell(p, 0), -1) << str(p) << " from a seed";
  }
}

TEST_F(Locator, TheExchangeKnowsItsBoxAndOwners)
{
  // one rank: its box is the mesh's, it owns every point of it (the periodic directions and
  // the wrap are set when the DEM is attached, which this test has not)
  const Foam::particleLocator locator(*mesh_);
  const Foam::particleExchange exchange(*mesh_, locator);
  const Foam::boundBox &box = exchange.domain();
  EXPECT_NEAR(box.min().x(), 0.0, 1e-15);
  EXPECT_NEAR(box.max().x(), 0.01, 1e-15);
  EXPECT_NEAR(box.max().y(), 0.008, 1e-15);
  EXPECT_NEAR(box.max().z(), 0.012, 1e-15);
  EXPECT_EQ(exchange.owner(Foam::point(0.009, 0.0005, 0.006)), 0);
  EXPECT_EQ(exchange.owner(Foam::point(0.0, 0.0, 0.0)), 0);             // the closed lower faces
  EXPECT_EQ(exchange.owner(Foam::point(0.005, 0.004, 0.0125)), -1);     // above the top wall
  EXPECT_TRUE(exchange.ballInside(Foam::point(0.005, 0.004, 0.006), 0.001));
  EXPECT_FALSE(exchange.ballInside(Foam::point(0.0005, 0.004, 0.006), 0.001));
  EXPECT_EQ(exchange.matchingProcessorGrid(), "1 1 1");
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);      // the exchange duplicates the world's communicator
  ::testing::InitGoogleTest(&argc, argv);
  const int failed = RUN_ALL_TESTS();
  MPI_Finalize();
  return failed;
}
