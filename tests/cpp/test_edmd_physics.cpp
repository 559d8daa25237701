// Physics checks of the EDMD engine against references nobody here wrote:
// the hard-disk equation of state, Haff's cooling law with the Enskog
// collision frequency, and exact energy conservation when e = 1.

#include "builders.h"
#include "edmd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace sandswim::edmd;

namespace {

// run until at least `collisions` more collisions happened (in chunks of dt)
void run_collisions(Engine &e, uint64_t collisions, double dt)
{
  const uint64_t target = e.counters().collisions + collisions;
  while (e.counters().collisions < target) e.run_until(e.time() + dt);
}

Scene periodic_gas()
{
  return gas_scene(1.0, 5);
}

/* ----------------------------------------------------------------------
   Reference equation of state of the hard-disk fluid: the virial series
   with the exact B2..B10, resummed as Z (1 - eta)^2 = 1 + sum d_k eta^k.
   Reduced virial coefficients B_n / B_2^(n-1):
     B3: 4/3 - sqrt(3)/pi (exact); B4: 2 - 9 sqrt(3)/(2 pi) + 10/pi^2 (exact);
     B5..B10: 0.33355604, 0.1988425, 0.11486728, 0.0649930, 0.0362193,
     0.0199537 (N. Clisby and B. M. McCoy, J. Stat. Phys. 122, 15 (2006),
     Table 2).  With B2 rho = 2 eta the series is Z = 1 + sum c_k eta^k,
     c_k = 2^k B_(k+1)/B_2^k.  The first coefficients of Z (1-eta)^2 from
     these, 0.128016 and 0.001816, match the Tejero-Cuesta fit (0.128018,
     0.0018188).  The neglected tail (B11 on) is below 1e-4 relative at
     eta = 0.6.  Henderson's Z = (1 + eta^2/8)/(1 - eta)^2 (Mol. Phys. 30,
     971 (1975)) agrees to 0.1% at 0.3, 0.5% at 0.5 and is 1.2% high at 0.6.
------------------------------------------------------------------------- */

double hard_disk_z(double eta)
{
  const double b[10] = {0.0,
                        1.0,    // B2/B2
                        4.0 / 3.0 - std::sqrt(3.0) / M_PI,
                        2.0 - 9.0 * std::sqrt(3.0) / (2.0 * M_PI) + 10.0 / (M_PI * M_PI),
                        0.33355604,
                        0.1988425,
                        0.11486728,
                        0.0649930,
                        0.0362193,
                        0.0199537};
  // c_k for k = 0..9 (coefficient of eta^k in Z)
  double c[10];
  c[0] = 1.0;
  for (int k = 1; k < 10; ++k) c[k] = std::pow(2.0, k) * b[k];
  // d_k of Z (1 - eta)^2, summed to eta^9
  double z = 0.0;
  for (int k = 0; k < 10; ++k) {
    double d = c[k];
    if (k >= 1) d -= 2.0 * c[k - 1];
    if (k >= 2) d += c[k - 2];
    z += d * std::pow(eta, k);
  }
  return z / ((1.0 - eta) * (1.0 - eta));
}

double henderson_z(double eta)
{
  return (1.0 + eta * eta / 8.0) / ((1.0 - eta) * (1.0 - eta));
}

}    // namespace

/* ----------------------------------------------------------------------
   e = 1 everywhere: energy conserved to 1e-10 relative over 1e6 collisions
------------------------------------------------------------------------- */

TEST(EdmdPhysics, ElasticGasConservesEnergy)
{
  Engine e(periodic_gas(), hex_lattice(40, 40, 0.6, 0.15, 3));
  const double e0 = e.energy().total();
  run_collisions(e, 1000000, 0.5);
  const EnergyTerms E = e.energy();
  EXPECT_LT(std::fabs(E.total() - e0) / e0, 1e-10) << "drift " << (E.total() - e0) / e0;
  EXPECT_EQ(E.dissipated, 0.0);
  EXPECT_EQ(e.check_invariants(), "");
  EXPECT_LT(e.check_overlaps().worst, 1e-12);
}

TEST(EdmdPhysics, ElasticBedWithGravityAndLidConservesEnergy)
{
  BedSpec spec;
  spec.columns = 30;
  spec.layers = 16;
  spec.seed = 2;
  Scene sc;
  sc.gravity = 1.0;
  sc.lid = true;
  sc.lid_density = 5.0;
  sc.restitution_grain = 1.0;
  sc.temperature = 2.0;
  Engine e(sc, lattice_bed(spec));
  const EnergyTerms E0 = e.energy();
  run_collisions(e, 1000000, 0.2);
  const EnergyTerms E = e.energy();
  EXPECT_GT(e.counters().wall, 1000u);
  EXPECT_GT(e.counters().lid, 1000u);
  EXPECT_GT(E.potential, 0.0);
  const double scale = E0.total();
  EXPECT_LT(std::fabs(E.total() - E0.total()) / scale, 1e-10)
      << "drift " << (E.total() - E0.total()) / scale;
  EXPECT_EQ(e.check_invariants(), "");
  EXPECT_LT(e.check_overlaps().worst, 1e-12);
}

/* ----------------------------------------------------------------------
   the engine runs the kernel of the scene's effects; the general kernel
   (walls, swimmer and dissipation compiled in, switched at run time)
   takes the same trajectory bit for bit, for every kind of scene (14,
   among them each pair class as the only dissipative one): the
   specialised kernels only leave out code that would do nothing
------------------------------------------------------------------------- */

namespace {

struct KernelCase {
  const char *name;
  Scene scene;
  DataFile data;
  double time;
  const char *kernel;
};

std::vector<KernelCase> kernel_cases()
{
  std::vector<KernelCase> cases;
  const DataFile gas = hex_lattice(20, 20, 0.5, 0.15, 8);
  cases.push_back({"elastic gas", periodic_gas(), gas, 40.0, "flat"});
  Scene cool = periodic_gas();
  cool.restitution_grain = 0.9;
  cool.tc = 0.0;
  cases.push_back({"inelastic gas", cool, gas, 5.0, "flat dissipation"});
  BedSpec spec;
  spec.columns = 16;
  spec.layers = 10;
  spec.seed = 4;
  Scene box;    // floor and a very heavy lid, no gravity, elastic
  box.restitution_grain = 1.0;
  box.temperature = 1.0;
  box.lid = true;
  box.lid_density = 1e4;
  cases.push_back({"elastic box with a floor", box, lattice_bed(spec), 20.0, "flat walls"});
  Scene lid = box;
  lid.gravity = 1.0;
  lid.lid_density = 5.0;
  cases.push_back({"elastic bed under a lid", lid, lattice_bed(spec), 20.0, "gravity walls"});
  Scene tc = lid;
  tc.restitution_grain = 0.7;
  tc.lid_density = 100.0;
  cases.push_back({"TC bed under a lid", tc, lattice_bed(spec), 10.0, "gravity walls dissipation"});
  const DataFile sbed = swimmer_bed(30, 16, 5.0, spec.seed);
  const Scene sw = with_swimmer(tc, 5.0, 1.0);
  cases.push_back({"swimmer in a TC bed", sw, sbed, 3.0, "gravity walls swimmer dissipation"});
  Scene esw = sw;
  esw.restitution_grain = 1.0;
  esw.restitution_swimmer = 1.0;
  cases.push_back({"swimmer in an elastic bed", esw, sbed, 3.0, "gravity walls swimmer"});
  // dissipation from one pair class only: each must pick the kernel with it
  auto inelastic = [](Scene sc, double Scene::*e) {
    sc.*e = 0.8;
    return sc;
  };
  const DataFile bed = lattice_bed(spec);
  cases.push_back({"inelastic floor only", inelastic(lid, &Scene::restitution_wall), bed, 20.0,
                   "gravity walls dissipation"});
  cases.push_back({"inelastic lid only", inelastic(lid, &Scene::lid_restitution), bed, 20.0,
                   "gravity walls dissipation"});
  cases.push_back({"inelastic swimmer contacts only", inelastic(esw, &Scene::restitution_swimmer),
                   sbed, 3.0, "gravity walls swimmer dissipation"});
  cases.push_back({"box with an inelastic floor", inelastic(box, &Scene::restitution_wall), bed,
                   20.0, "flat walls dissipation"});
  // swimmers without gravity: on a floor under a lid, and in a periodic gas
  cases.push_back(
      {"swimmer in a box", with_swimmer(box, 5.0, 1.0), sbed, 3.0, "flat walls swimmer"});
  cases.push_back({"swimmer in a periodic gas", with_swimmer(periodic_gas(), 5.0, 1.0), sbed, 3.0,
                   "flat swimmer"});
  Scene cool_sw = with_swimmer(periodic_gas(), 5.0, 1.0);
  cool_sw.restitution_grain = 0.9;
  cases.push_back({"swimmer in a cooling gas", cool_sw, sbed, 3.0, "flat swimmer dissipation"});
  return cases;
}

}    // namespace

TEST(EdmdPhysics, EveryKernelEqualsTheGeneralOne)
{
  for (const KernelCase &k : kernel_cases()) {
    SCOPED_TRACE(k.name);
    Engine a(k.scene, k.data), b(k.scene, k.data);
    EXPECT_EQ(a.kernel(), k.kernel);
    b.use_general_kernel(true);
    const bool gravity = k.scene.gravity > 0.0;
    EXPECT_EQ(b.kernel(), std::string(gravity ? "gravity" : "flat") + " walls swimmer dissipation");
    a.run_until(k.time);
    b.run_until(k.time);
    EXPECT_GT(a.counters().collisions, 4000u);
    EXPECT_EQ(a.counters().events, b.counters().events);
    EXPECT_EQ(a.counters().collisions, b.counters().collisions);
    EXPECT_EQ(a.counters().wall, b.counters().wall);
    EXPECT_EQ(a.counters().lid, b.counters().lid);
    EXPECT_EQ(a.counters().tc_elastic, b.counters().tc_elastic);
    EXPECT_EQ(a.positions(), b.positions());
    EXPECT_EQ(a.velocities(), b.velocities());
    EXPECT_EQ(a.radii(), b.radii());
    EXPECT_EQ(a.lid_height(), b.lid_height());
    EXPECT_EQ(a.energy().dissipated, b.energy().dissipated);
    EXPECT_EQ(a.energy().work_inflation, b.energy().work_inflation);
  }
}

/* ----------------------------------------------------------------------
   Equation of state from the collision virial, within 1% of the
   reference (statistical error at 1.5e6 collisions is about 0.2%)
------------------------------------------------------------------------- */

TEST(EdmdPhysics, HardDiskEquationOfState)
{
  for (double phi : {0.3, 0.5, 0.6}) {
    Engine e(periodic_gas(), hex_lattice(40, 40, phi, 0.0, 17));
    run_collisions(e, 400000, 0.5);    // melt the lattice, equilibrate
    e.reset_virial();
    run_collisions(e, 1500000, 0.5);
    const double z = e.compressibility();
    const double ref = hard_disk_z(phi);
    std::printf("phi %.2f: Z = %.4f, virial-series EOS %.4f (%.2f%%), Henderson %.4f\n", phi, z,
                ref, 100.0 * (z / ref - 1.0), henderson_z(phi));
    EXPECT_NEAR(z / ref, 1.0, 0.01) << "phi " << phi;
  }
  // the reference itself against Henderson where Henderson is good
  EXPECT_NEAR(hard_disk_z(0.3) / henderson_z(0.3), 1.0, 0.002);
  EXPECT_NEAR(hard_disk_z(0.5) / henderson_z(0.5), 1.0, 0.006);
}

/* ----------------------------------------------------------------------
   Haff's law: T(t) = T0 / (1 + t/tau)^2, 1/tau = (1 - e^2) omega_E / 4,
   omega_E = 2 n sigma g(sigma) sqrt(pi T0 / m) (2D Enskog collision
   frequency), g(sigma) = (1 - 7 eta/16)/(1 - eta)^2 (Henderson).
   P. K. Haff, J. Fluid Mech. 134, 401 (1983); the 2D form as in
   S. Luding et al., Phys. Rev. E 58, 3416 (1998).  Early times only:
   t <= tau, before shear and clustering modes grow (measured: the decay
   slows by 4% at t = tau and 6% at 1.5 tau in a box of 2500 disks).
   Tolerance 5%; the initial collision rate must match omega_E to 3%.
------------------------------------------------------------------------- */

TEST(EdmdPhysics, HaffCoolingLaw)
{
  const double eta = 0.15, e_n = 0.9;
  Scene sc = periodic_gas();
  sc.restitution_grain = e_n;
  sc.tc = 0.0;
  const DataFile d = hex_lattice(50, 50, eta, 0.0, 23);
  // melt the lattice elastically first, then switch dissipation on
  Scene melt = periodic_gas();
  Engine warm(melt, d);
  warm.run_until(10.0);
  DataFile d2 = d;
  const auto x = warm.positions(), v = warm.velocities();
  for (std::size_t i = 0; i < d2.size(); ++i) {
    d2.x[i] = x[2 * i];
    d2.y[i] = x[2 * i + 1];
    d2.vx[i] = v[2 * i];
    d2.vy[i] = v[2 * i + 1];
  }
  sc.temperature = 1.0;    // rescaled to exactly T0 = 1 from these velocities' directions
  Engine e(sc, d2);
  const int n = e.size();
  const double T0 = e.energy().kinetic / n;
  const double area = (d.xhi - d.xlo) * (d.yhi - d.ylo);
  const double density = n / area, sigma = 1.0, m = M_PI / 4.0;
  const double g = (1.0 - 7.0 * eta / 16.0) / ((1.0 - eta) * (1.0 - eta));
  const double omega = 2.0 * density * sigma * g * std::sqrt(M_PI * T0 / m);
  const double tau = 4.0 / ((1.0 - e_n * e_n) * omega);
  const uint64_t c0 = e.counters().collisions;
  e.run_until(0.02 * tau);
  const double rate = 2.0 * (e.counters().collisions - c0) / (n * 0.02 * tau);
  std::printf("collision frequency %.4f, Enskog %.4f\n", rate, omega);
  EXPECT_NEAR(rate / omega, 1.0, 0.03);
  for (double f : {0.25, 0.5, 1.0}) {
    e.run_until(f * tau);
    const double T = e.energy().kinetic / n;
    const double haff = T0 / ((1.0 + f) * (1.0 + f));
    std::printf("t/tau %.2f: T/T0 = %.4f, Haff %.4f (%.2f%%)\n", f, T / T0, haff / T0,
                100.0 * (T / haff - 1.0));
    EXPECT_NEAR(T / haff, 1.0, 0.05) << "t/tau " << f;
  }
  // the energy balance holds with dissipation: kinetic + dissipated = initial
  const EnergyTerms E = e.energy();
  EXPECT_LT(std::fabs(E.residual) / E.initial, 1e-11);
}

/* ----------------------------------------------------------------------
   floor and lid pressures against the collision virial: an elastic gas
   (N = 400, g = 0) between the floor and a lid 1e9 times heavier than a
   grain row (it moves by ~1e-4 over the run).  The virial theorem along y,
   sum m vy^2 + sum sigma J n_y^2 / dt = P Lx (H - d) (floor and lid contact
   at centre heights d/2 and H - d/2), makes the three equal in a steady
   state.  Statistics: 5 velocity seeds at phi = 0.3 scatter by 0.2-0.4%;
   tolerance 1%.  Measured here: floor -0.06%, lid +0.01% (phi = 0.3);
   floor -0.004%, lid -0.001% (phi = 0.5)
------------------------------------------------------------------------- */

TEST(EdmdPhysics, FloorAndLidPressuresMatchVirial)
{
  for (double phi : {0.3, 0.5}) {
    const DataFile gas = hex_lattice(20, 20, phi, 0.0, 4);
    Scene sc;
    sc.lid = true;
    sc.lid_density = 1e9;
    sc.lid_height = gas.yhi;
    sc.lid_height_set = true;
    sc.restitution_grain = 1.0;
    sc.temperature = 1.0;
    sc.seed = 2;
    Engine e(sc, gas);
    e.run_until(20.0);    // melt the lattice
    e.reset_virial();
    e.run_until(420.0);
    const Pressures p = e.pressures();
    EXPECT_DOUBLE_EQ(p.window, 400.0);
    EXPECT_GT(e.counters().wall, 4000u);
    EXPECT_NEAR(p.floor / p.virial, 1.0, 0.01) << "phi " << phi;
    EXPECT_NEAR(p.lid / p.virial, 1.0, 0.01) << "phi " << phi;
    // and it is the hard-disk gas pressure: Z = P Lx (H - d) / (N T) against
    // Henderson's Z = (1 + phi^2/8)/(1 - phi)^2 (Mol. Phys. 30, 971 (1975))
    // at the nominal phi, 3% (the wall layers shift the density by O(d/H);
    // measured +0.07% and -0.4%)
    const double T = e.energy().kinetic / e.size();
    const double height = e.lid_height() - gas.ylo - 1.0;
    const double Z = p.virial * e.box_width() * height / (e.size() * T);
    const double henderson = (1.0 + phi * phi / 8.0) / ((1.0 - phi) * (1.0 - phi));
    EXPECT_NEAR(Z / henderson, 1.0, 0.03) << "phi " << phi;
  }
  // a periodic box has neither wall
  Scene pg;
  pg.periodic_y = true;
  pg.temperature = 1.0;
  Engine g(pg, hex_lattice(10, 10, 0.3, 0.0, 1));
  g.run_until(1.0);
  EXPECT_TRUE(std::isnan(g.pressures().floor));
  EXPECT_TRUE(std::isnan(g.pressures().lid));
  EXPECT_GT(g.pressures().virial, 0.0);
}
