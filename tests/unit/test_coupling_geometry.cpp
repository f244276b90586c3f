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
//    box, the processor grid LIGGGHTS is given;
//  - particleFilter on that mesh: the totals conserved to round-off through walls and periodic
//    faces, no new extremes (a monotone diffusion), the filter of values the adjoint of the
//    filter of totals (what a particle gives and what it reads go through one kernel), a linear
//    profile between walls at its values kept exactly (the odd image at a no-slip wall), and no
//    flux along z without filterHeight;
//  - the shares (particleShares, interpolation shares) on that mesh: the deposit's shares kept
//    give the deposit's cell totals again, and a field read with them weighs each particle as
//    its give does (sum_p q_p u_p = sum_c T(q)_c U_c, through the filter too), so the drag moved
//    to the cells' own velocities (solidVolume::ownCellDrag) sums to zero;
//  - selfDisturbance (the disturbance a force given and read through a Gaussian makes at its
//    centre): the unbounded Stokes self-mobility, isotropic against the closed form
//    sqrt(2/pi)/(6 pi s) (Cortez 2001's blob) and anisotropic against the direct sum of the
//    Stokeslet's Fourier integral over the directions; the no-slip wall's image against
//    Blake's (1971) -3/(32 pi h) along the wall and -3/(16 pi h) normal to it as s/h -> 0, and
//    cancelling the unbounded part as the wall comes to the centre; the Oseen factor 1 at
//    Re 0, falling with Re, against the Oseen Fourier integral summed directly; the hand-over.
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
#include "particleFilter.H"
#include "particleInterpolation.H"
#include "solidVolume.H"
#include "selfDisturbance.H"
#include "fixedValueFvPatchFields.H"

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


// The filter on the graded, periodic mesh of Locator
class Filter : public Locator
{
 protected:
  // Random values in [lo, hi) per cell
  static Foam::scalarField random(int seed, double lo, double hi)
  {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> u(lo, hi);
    Foam::scalarField f(mesh_->nCells());
    forAll(f, c) f[c] = u(gen);
    return f;
  }

  // A cell field of these values whose walls are zeroGradient or fixed at the given values
  static Foam::tmp<Foam::volScalarField> field(const Foam::scalarField &values, bool fixedWalls,
                                               double wallValue = 0.0)
  {
    Foam::tmp<Foam::volScalarField> tf(new Foam::volScalarField(
        Foam::IOobject("q", time_->timeName(), *mesh_), *mesh_,
        Foam::dimensionedScalar(Foam::dimless, Foam::Zero),
        fixedWalls ? "fixedValue" : "zeroGradient"));
    tf.ref().primitiveFieldRef() = values;
    if (fixedWalls)
      for (auto &pf : tf.ref().boundaryFieldRef())
        if (!pf.coupled()) pf == wallValue;
    tf.ref().correctBoundaryConditions();
    return tf;
  }
};

TEST_F(Filter, ConservesTheTotalsWithNoNewExtremes)
{
  Foam::particleFilter filter(*mesh_, Foam::vector(1.5, 1.5, 1.0));
  filter.scale(2e-3);
  ASSERT_GT(filter.nSub(), 1);
  const Foam::scalarField& V = mesh_->V();
  const Foam::scalarField density = random(1, 0.0, 1.0);
  Foam::scalarField total(density * V);
  const double before = Foam::sum(total);
  filter.filterTotals(total);
  EXPECT_NEAR(Foam::sum(total), before, 1e-13 * before);
  const Foam::scalarField after(total / V);
  EXPECT_LE(Foam::max(after), Foam::max(density) + 1e-15);
  EXPECT_GE(Foam::min(after), Foam::min(density) - 1e-15);
  EXPECT_LT(Foam::max(after) - Foam::min(after), 0.5 * (Foam::max(density) - Foam::min(density)))
      << "the filter spreads";
}

TEST_F(Filter, WhatIsReadIsTheAdjointOfWhatIsGiven)
{
  // sum_c V (G s) u = sum_c V s (G u): a particle's share s given through the filter and a
  // field u read through it weigh each other alike, through walls (zeroGradient, and fixed
  // walls where the kernel does not reach along z) and periodic faces
  const Foam::scalarField& V = mesh_->V();
  const Foam::scalarField s = random(2, 0.0, 1.0), u = random(3, -1.0, 1.0);
  struct Setting { Foam::vector widths; bool fixedWalls; };
  for (const Setting& k : {Setting{Foam::vector(1.5, 1.5, 1.0), false},
                           Setting{Foam::vector(2.0, 1.0, 0.0), true}}) {
    Foam::particleFilter filter(*mesh_, k.widths);
    filter.scale(2e-3);
    Foam::scalarField given(s * V);
    filter.filterTotals(given);
    const Foam::scalarField read = filter.filtered(field(u, k.fixedWalls)())().primitiveField();
    const double a = Foam::sum(given * u), b = Foam::sum(V * s * read);
    EXPECT_NEAR(a, b, 1e-13 * Foam::sum(V)) << "widths " << k.widths.z();
    EXPECT_GT(std::abs(a - Foam::sum(V * s * u)), 1e-6 * Foam::sum(V)) << "the filter acts";
  }
}

TEST_F(Filter, KeepsALinearProfileBetweenWallsAtItsValues)
{
  // u = g z between a wall at z = 0 holding 0 and one at the top holding g H: the odd image
  // of a no-slip wall keeps the shear exactly (the even image would not)
  const double g = 3.0, top = 0.012;
  const Foam::scalarField z(mesh_->C().primitiveField().component(Foam::vector::Z));
  Foam::volScalarField u(field(g * z, true, 0.0));
  for (auto &pf : u.boundaryFieldRef())
    if (!pf.coupled())
      forAll(pf, k) pf[k] = g * pf.patch().Cf()[k].z();
  Foam::particleFilter filter(*mesh_, Foam::vector(1.5, 1.5, 1.5));
  filter.scale(2e-3);
  const Foam::scalarField read = filter.filtered(u)().primitiveField();
  EXPECT_LT(Foam::max(Foam::mag(read - g * z)), 1e-12 * g * top);
  const Foam::scalarField even = filter.filtered(field(g * z, false)())().primitiveField();
  EXPECT_GT(Foam::max(Foam::mag(even - g * z)), 1e-3 * g * top) << "zeroGradient walls bend it";
}

TEST_F(Filter, WithoutFilterHeightNothingMovesAlongZ)
{
  // values that change along z only stay as they are under a horizontal kernel
  const Foam::scalarField& V = mesh_->V();
  const Foam::scalarField z(mesh_->C().primitiveField().component(Foam::vector::Z));
  Foam::particleFilter filter(*mesh_, Foam::vector(2.0, 2.0, 0.0));
  filter.scale(2e-3);
  Foam::scalarField total(Foam::sqr(z) * V);
  filter.filterTotals(total);
  EXPECT_LT(Foam::max(Foam::mag(total / V - Foam::sqr(z))), 1e-13 * 0.012 * 0.012);
}

TEST_F(Filter, WithoutWallValuesTheReadIsTheAdjointAtWallsToo)
{
  // a kernel that reaches the no-slip walls (filterHeight): the read with the walls' values
  // (the odd image) is not the adjoint of the give there; without them (interpolation shares)
  // it is
  const Foam::scalarField& V = mesh_->V();
  const Foam::scalarField s = random(4, 0.0, 1.0), u = random(5, -1.0, 1.0);
  Foam::particleFilter filter(*mesh_, Foam::vector(1.5, 1.5, 1.5));
  filter.scale(2e-3);
  Foam::scalarField given(s * V);
  filter.filterTotals(given);
  const Foam::tmp<Foam::volScalarField> uf(field(u, true, 0.0));
  const Foam::scalarField adjoint = filter.filtered(uf(), false)().primitiveField();
  const Foam::scalarField odd = filter.filtered(uf())().primitiveField();
  EXPECT_NEAR(Foam::sum(given * u), Foam::sum(V * s * adjoint), 1e-13 * Foam::sum(V));
  EXPECT_GT(std::abs(Foam::sum(given * u) - Foam::sum(V * s * odd)), 1e-4 * Foam::sum(V))
      << "the walls' values are felt";
}

TEST_F(Filter, WhatAParticleReadsWithItsSharesIsWhatItGives)
{
  const Foam::particleLocator locator(*mesh_);
  Foam::particleExchange exchange(*mesh_, locator);
  Foam::dictionary dict;
  dict.add("voidFraction", Foam::word("divided"));
  Foam::autoPtr<Foam::voidFractionModel> model =
      Foam::voidFractionModel::New(dict, locator, exchange);

  // spheres of 1 mm astride the cells' faces and at the walls (overlapping them, as a contact
  // does), none astride the periodic faces (their wrap is the DEM's)
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> x(0.0006, 0.0094), y(0.0006, 0.0074), z(0.0004, 0.0116);
  Foam::coupledParticles particles;
  std::vector<double> q;
  for (int i = 0; i < 60; ++i) {
    const Foam::point at(x(gen), y(gen), z(gen));
    particles.tag.append(i + 1);
    particles.position.append(at);
    particles.velocity.append(Foam::vector(0.1 * x(gen), 0.0, 0.0));
    particles.radius.append(0.5e-3);
    particles.origin.append(0);
    particles.index.append(i);
    particles.drag.append(Foam::vector(1e-6, 0.0, 0.0));
    particles.dragCoeff.append(1e-5);
    particles.mass.append(1e-6);
    particles.cell.append(locator.findCell(at, -1));
    ASSERT_GE(particles.cell.last(), 0) << str(at);
    q.push_back(z(gen));
  }
  const Foam::UList<Foam::scalar> qs(q.data(), Foam::label(q.size()));

  // a velocity held at zero on the walls
  Foam::volVectorField U(Foam::IOobject("U", time_->timeName(), *mesh_), *mesh_,
                         Foam::dimensionedVector(Foam::dimVelocity, Foam::Zero), "fixedValue");
  {
    const Foam::scalarField a = random(8, -1.0, 1.0), b = random(9, -1.0, 1.0);
    forAll(U, c) U[c] = Foam::vector(a[c], b[c], a[c] * b[c]);
    for (auto &pf : U.boundaryFieldRef())
      if (!pf.coupled()) pf == Foam::vector::zero;
  }

  for (const Foam::vector widths : {Foam::vector::zero, Foam::vector(1.5, 1.5, 1.0)}) {
    Foam::particleFilter filter(*mesh_, widths);
    filter.scale(1e-3);
    Foam::solidVolume solid(*mesh_, locator, model(), exchange, 0.01, filter, false);
    solid.deposit(particles);
    solid.filter(false);
    const Foam::particleShares &shares = solid.shares();
    ASSERT_EQ(shares.size(), particles.size());

    // the shares kept give the deposit's cell totals again
    Foam::scalarField volumes(particles.size());
    forAll(volumes, i) volumes[i] = particles.volume(i);
    Foam::scalarField again(mesh_->nCells());
    shares.depositTotals(volumes, again);
    filter.filterTotals(again);
    EXPECT_LT(Foam::max(Foam::mag(again - solid.volume())), 1e-13 * Foam::max(solid.volume()));

    // read: through the adjoint filter, then the shares
    const Foam::particleInterpolation interp(*mesh_, "shares", shares);
    const Foam::tmp<Foam::volVectorField> Uf(filter.filtered(U, false));
    const Foam::vectorField support(interp.support(Uf()));
    Foam::vector read = Foam::Zero;
    Foam::scalar magRead = 0;
    Foam::List<Foam::vector> u(particles.size());
    forAll(u, i) {
      u[i] = interp.interpolate(Uf(), support, particles, i);
      read += q[i] * u[i];
      magRead += q[i] * Foam::mag(u[i]);
    }
    Foam::scalarField given(mesh_->nCells());
    shares.depositTotals(qs, given);
    filter.filterTotals(given);
    const Foam::vector gave = Foam::sum(given * U.primitiveField());
    EXPECT_LT(Foam::mag(read - gave), 1e-13 * magRead) << "widths " << str(widths);

    // the drag moved to the cells' own velocities: zero in sum, not in every cell
    solid.readTotals(qs, u);
    const Foam::vectorField moved(solid.ownCellDrag(U));
    EXPECT_LT(Foam::mag(Foam::sum(moved)), 1e-13 * magRead);
    EXPECT_GT(Foam::max(Foam::mag(moved)), 1e-3 * magRead / particles.size());
  }
}

TEST(SelfMobility, IsotropicIsTheBlobsClosedForm)
{
  for (double sigma : {1e-4, 1e-3, 3e-3}) {
    const Foam::Pair<Foam::scalar> c = Foam::selfDisturbance::gaussian(sigma, sigma);
    const double exact = std::sqrt(2 / M_PI) / (6 * M_PI * sigma);   // per unit viscosity
    EXPECT_NEAR(c.first(), exact, 1e-12 * exact);
    EXPECT_NEAR(c.second(), exact, 1e-12 * exact);
  }
}

TEST(SelfMobility, AnisotropicIsTheStokesletOverTheDirections)
{
  // u(0) = F/(mu (2 pi)^3) int dOmega (1 - k_i^2) int dk exp(-k^2 a(k^)/2), a = k^ . S k^:
  // the radial integral is sqrt(pi/(2a)); the directions summed by a fine midpoint rule in
  // (theta, phi), independent of the quadrature under test
  for (auto s : {std::pair<double, double>{3e-3, 0.75e-3}, {2e-3, 2e-3 / 8},
                 {1e-3, 2e-3}, {1e-3, 1.0003e-3}}) {
    const int nt = 2000, np = 64;
    double ux = 0, uz = 0;
    for (int i = 0; i < nt; ++i) {
      const double th = M_PI * (i + 0.5) / nt, st = std::sin(th), ct = std::cos(th);
      const double a = s.first * s.first * st * st + s.second * s.second * ct * ct;
      const double radial = std::sqrt(M_PI / (2 * a));
      for (int j = 0; j < np; ++j) {
        const double ph = 2 * M_PI * (j + 0.5) / np, kx = st * std::cos(ph);
        const double dOmega = st * (M_PI / nt) * (2 * M_PI / np);
        ux += (1 - kx * kx) * radial * dOmega;
        uz += (1 - ct * ct) * radial * dOmega;
      }
    }
    const double scale = 1 / std::pow(2 * M_PI, 3);                 // per unit viscosity
    const Foam::Pair<Foam::scalar> c = Foam::selfDisturbance::gaussian(s.first, s.second);
    EXPECT_NEAR(c.first(), ux * scale, 1e-5 * ux * scale) << s.first << " " << s.second;
    EXPECT_NEAR(c.second(), uz * scale, 1e-5 * uz * scale) << s.first << " " << s.second;
  }
}

TEST(SelfDisturbance, WallImageTendsToBlakesPointForce)
{
  for (double h : {1e-3, 5e-3}) {
    const Foam::Pair<Foam::scalar> img = Foam::selfDisturbance::wallImage(h / 200, h);
    EXPECT_NEAR(img.first(), -3 / (32 * M_PI * h), 5e-3 * 3 / (32 * M_PI * h));
    EXPECT_NEAR(img.second(), -3 / (16 * M_PI * h), 5e-3 * 3 / (16 * M_PI * h));
  }
  // a force at the wall: the image takes off what the unbounded disturbance gives along it
  // (no-slip), for a horizontal Gaussian (s_z -> 0)
  const double s = 2e-3;
  const Foam::Pair<Foam::scalar> img = Foam::selfDisturbance::wallImage(s, 1e-9 * s);
  const Foam::Pair<Foam::scalar> free = Foam::selfDisturbance::gaussian(s, 1e-9 * s);
  EXPECT_NEAR(img.first() + free.first(), 0.0, 1e-6 * free.first());
  // and it weakens monotonically away from the wall
  double last = -1e300;
  for (double eta : {0.1, 0.3, 1.0, 3.0, 10.0}) {
    const double along = Foam::selfDisturbance::wallImage(s, eta * s).first();
    EXPECT_LT(along, 0.0);
    EXPECT_GT(along, last);
    last = along;
  }
}

TEST(SelfDisturbance, OseenFactorIsTheOseenIntegralOverStokes)
{
  EXPECT_DOUBLE_EQ(Foam::selfDisturbance::oseen(0.0), 1.0);
  // int d^3K e^(-K^2/2) (1 - c^2)/K^2 / (1 + (Re c/K)^2), c the cosine to the flow, by a midpoint
  // sum in (K, c), over the same with Re = 0
  double last = 1.0;
  for (double re : {0.3, 1.0, 3.0, 10.0, 30.0}) {
    const int nk = 4000, nc = 400;
    double oseen = 0, stokes = 0;
    for (int i = 0; i < nk; ++i) {
      const double k = 10.0 * (i + 0.5) / nk, g = std::exp(-0.5 * k * k);
      for (int j = 0; j < nc; ++j) {
        const double c = -1 + 2.0 * (j + 0.5) / nc, b = re * c / k;
        oseen += g * (1 - c * c) / (1 + b * b);
        stokes += g * (1 - c * c);
      }
    }
    const double f = Foam::selfDisturbance::oseen(re);
    EXPECT_NEAR(f, oseen / stokes, 2e-4) << "Re " << re;
    EXPECT_LT(f, last);
    last = f;
  }
}

TEST(SelfDisturbance, HandsOverToNoneAtTheBedSurface)
{
  EXPECT_EQ(Foam::selfDisturbance::handOver(1.0), 1.0);
  EXPECT_EQ(Foam::selfDisturbance::handOver(0.7), 0.0);
  EXPECT_EQ(Foam::selfDisturbance::handOver(0.43), 0.0);
  EXPECT_NEAR(Foam::selfDisturbance::handOver(0.85), 0.5, 1e-15);
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);      // the exchange duplicates the world's communicator
  ::testing::InitGoogleTest(&argc, argv);
  const int failed = RUN_ALL_TESTS();
  MPI_Finalize();
  return failed;
}
