// The Watt II and Stephenson III six-bars of input/: loop closure over a revolution, velocities
// and accelerations equal central differences of positions, every body's free-body balance, the
// drive power equals the rate of the rigid kinetic energy, and whole runs stay finite.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "MechanismTestKit.hpp"
#include "analyses/Simulation.hpp"
#include "mechanisms/Linkage.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;
const char* kScenes[] = {FLEXLINK_SOURCE_DIR "/input/watt_sixbar.yaml", FLEXLINK_SOURCE_DIR "/input/stephenson_sixbar.yaml"};

struct Built {
  Scene scene;
  Model model;
  const Linkage& linkage() const { return dynamic_cast<const Linkage&>(*model.mechanism); }
};
Built build(const char* file) {
  Scene scene = load_scene(file);
  Model model = build_model(scene);
  return {std::move(scene), std::move(model)};
}

double perp_dot(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return testkit::cross(a, b); }

TEST(LinkageSixBar, LoopClosesOverARevolution) {
  for (const char* file : kScenes) {
    const Built b = build(file);
    const LinkageKinematics& k = b.linkage().kinematics();
    EXPECT_EQ(k.body_count(), 5) << file;
    EXPECT_EQ(k.loop_count(), 2) << file;
    EXPECT_EQ(k.mobility(), 1) << file;
    double worst = 0;
    for (int i = 0; i <= 3600; ++i) {
      const double th = 2 * kPi * i / 3600.0;
      const LinkagePose p = k.pose({.theta = th, .omega = 20, .alpha = 3}, 0);
      worst = std::max(worst, k.residual(p.q, th).cwiseAbs().maxCoeff());
      // Every revolute joint's two points coincide, measured from the bodies' frames.
      for (std::size_t j = 0; j < k.spec().joints.size(); ++j) {
        const LinkageJoint& jt = k.spec().joints[j];
        auto where = [&](const std::string& body) -> Eigen::Vector2d {
          const int bi = k.body_index(body);
          if (bi < 0) {
            for (const auto& pt : k.spec().points)
              if (pt.name == jt.point) return pt.at;
          }
          return k.point(p, bi, k.local_point(bi, jt.point));
        };
        worst = std::max(worst, (where(jt.first) - where(jt.second)).norm());
      }
    }
    EXPECT_LE(worst, 1e-12) << file;
  }
}

TEST(LinkageSixBar, VelocitiesAndAccelerationsEqualCentralDifferences) {
  for (const char* file : kScenes) {
    const Built b = build(file);
    const LinkageKinematics& k = b.linkage().kinematics();
    const DriveLaw& law = b.linkage().drive();
    const double h = 1e-6;
    double worst = 0;
    for (int i = 0; i <= 50; ++i) {
      const double t = 0.02 * i;  // the spin-up and the steady part
      const LinkagePose p = k.pose(law.at(t), t), pp = k.pose(law.at(t + h), t + h), pm = k.pose(law.at(t - h), t - h);
      const double w = std::abs(p.drive.omega) + 1, a = p.drive.omega * p.drive.omega + std::abs(p.drive.alpha) + 1;
      for (int c = 0; c < p.q.size(); ++c) {
        const double len = c % 3 == 2 ? 1.0 : 0.1;  // angles and the crank length
        worst = std::max(worst, std::abs((pp.q[c] - pm.q[c]) / (2 * h) - p.qd[c]) / (w * len));
        worst = std::max(worst, std::abs((pp.qd[c] - pm.qd[c]) / (2 * h) - p.qdd[c]) / (a * len));
      }
    }
    EXPECT_LE(worst, 1e-7) << file;
  }
}

TEST(LinkageSixBar, EveryBodyIsInEquilibrium) {
  for (const char* file : kScenes) {
    const Built b = build(file);
    const LinkageKinematics& k = b.linkage().kinematics();
    const LinkageSpec& s = k.spec();
    const DriveLaw& law = b.linkage().drive();
    double worst_f = 0, worst_m = 0, scale = 0;
    for (int i = 0; i <= 100; ++i) {
      const double t = 0.01 * i;
      const LinkagePose p = k.pose(law.at(t), t);
      const LinkageReactions r = k.reactions(p);
      for (int bi = 0; bi < k.body_count(); ++bi) {
        const auto [D, Dm] = k.inertia_load(p, bi);
        const Eigen::Vector2d o = p.q.segment<2>(3 * bi);
        Eigen::Vector2d F = D;
        double M = Dm;
        for (std::size_t j = 0; j < s.joints.size(); ++j) {
          const LinkageJoint& jt = s.joints[j];
          const double sign = jt.second == s.bodies[bi].name ? 1.0 : jt.first == s.bodies[bi].name ? -1.0 : 0.0;
          if (sign == 0) continue;
          const Eigen::Vector2d at = k.point(p, bi, k.local_point(bi, jt.point));
          F += sign * r.joint[j];
          M += perp_dot(at - o, sign * r.joint[j]);
          scale = std::max(scale, r.joint[j].norm());
          if (jt.name == s.driven_joint) M += sign * r.drive_torque;
        }
        worst_f = std::max(worst_f, F.norm());
        worst_m = std::max(worst_m, std::abs(M) / 0.1);  // per crank length
      }
      scale = std::max(scale, std::abs(r.drive_torque) / 0.1);
    }
    EXPECT_GT(scale, 1.0) << file;
    EXPECT_LE(worst_f, 1e-12 * scale) << file << ", force scale " << scale << " N";
    EXPECT_LE(worst_m, 1e-12 * scale) << file;
  }
}

// Rigid kinetic energy of every body: KE = m |r'|^2 / 2 + omega r' . (k x R S1) + S2 omega^2 / 2.
double kinetic_energy(const LinkageKinematics& k, const LinkagePose& p) {
  double ke = 0;
  for (int i = 0; i < k.body_count(); ++i) {
    const LinkageBody& b = k.spec().bodies[i];
    const double phi = p.q[3 * i + 2], w = p.qd[3 * i + 2];
    const Eigen::Vector2d v = p.qd.segment<2>(3 * i);
    const Eigen::Vector2d S(std::cos(phi) * b.first_moment.x() - std::sin(phi) * b.first_moment.y(),
                            std::sin(phi) * b.first_moment.x() + std::cos(phi) * b.first_moment.y());
    ke += 0.5 * b.mass * v.squaredNorm() + w * v.dot(Eigen::Vector2d(-S.y(), S.x())) + 0.5 * b.second_moment * w * w;
  }
  return ke;
}

TEST(LinkageSixBar, DrivePowerEqualsRateOfKineticEnergy) {
  for (const char* file : kScenes) {
    const Built b = build(file);
    const LinkageKinematics& k = b.linkage().kinematics();
    const DriveLaw& law = b.linkage().drive();
    // Central difference: truncation (omega h)^2 / 6 per harmonic, ~1e-9 of the power at h = 1e-6
    // (at h = 1e-5 it is ~1e-7 for the Watt chain's higher harmonics); round-off ~ eps KE / h.
    const double h = 1e-6;
    double worst = 0, scale = 0;
    for (int i = 1; i <= 99; ++i) {
      const double t = 0.01 * i;
      const LinkagePose p = k.pose(law.at(t), t);
      const double power = k.reactions(p).drive_torque * p.drive.omega;
      const double dke = (kinetic_energy(k, k.pose(law.at(t + h), t + h)) - kinetic_energy(k, k.pose(law.at(t - h), t - h))) / (2 * h);
      worst = std::max(worst, std::abs(power - dke));
      scale = std::max(scale, std::abs(power));
    }
    EXPECT_GT(scale, 0.1) << file;
    EXPECT_LE(worst, 1e-7 * scale) << file << ", power scale " << scale << " W";
  }
}

TEST(LinkageSixBar, WholeRunStaysFiniteAndBendsEveryFlexibleLink) {
  for (const char* file : kScenes) {
    Built b = build(file);
    const ElasticModel& sys = *b.model.system;
    std::vector<double> peak(sys.element_count(), 0.0);
    Eigen::VectorXd local;
    simulate(b.scene, b.model, [&](const State& s, const RigidState&) {
      ASSERT_TRUE(s.u.allFinite());
      for (int l = 0; l < sys.element_count(); ++l) {
        sys.local_values(l, s.u, local);
        if (local.size()) peak[l] = std::max(peak[l], local.cwiseAbs().maxCoeff());
      }
    });
    for (int l = 0; l < sys.element_count(); ++l) {
      if (sys.element(l).dofs() == 0) continue;
      EXPECT_GT(peak[l], 1e-7) << file << " " << sys.element(l).name();
      EXPECT_LT(peak[l], 1e-2) << file << " " << sys.element(l).name();
    }
  }
}

}  // namespace
}  // namespace flexlink
