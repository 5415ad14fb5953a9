// Forward kinematics and the Jacobian of the URDF chain, checked against
// MuJoCo's own kinematics of the same URDF file and against finite differences.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/SVD>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "sfrida/core/error.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/robot/kinematics.hpp"
#include "sfrida/render/mujoco_runtime.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/robot/scene_layout.hpp"

namespace sfrida::sim {
namespace {

const std::filesystem::path kModels = std::filesystem::path(SFRIDA_SOURCE_DIR) / "models";

JointVector random_q(const RobotModel& r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q(r.dof());
  for (int i = 0; i < r.dof(); ++i) {
    const auto& j = r.joints[static_cast<std::size_t>(i)];
    q[i] = j.lower + (j.upper - j.lower) * u(rng);
  }
  return q;
}

double rotation_angle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return std::abs(Eigen::AngleAxisd(A.transpose() * B).angle());
}

class RobotTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::filesystem::path urdf() const { return kModels / (GetParam() + ".urdf"); }
};

TEST_P(RobotTest, LoadsTheChainFromTheUrdf) {
  const RobotModel r = load_robot_model(urdf());
  const int n = GetParam() == "xarm7" ? 7 : 6;
  ASSERT_EQ(r.dof(), n);
  EXPECT_EQ(r.name, GetParam());
  EXPECT_EQ(r.base_link, "link_base");
  EXPECT_EQ(r.flange_link, "link" + std::to_string(n));
  EXPECT_EQ(r.tool_source, "urdf:brush_tip");
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(r.joints[static_cast<std::size_t>(i)].name, "joint" + std::to_string(i + 1));
    EXPECT_DOUBLE_EQ(r.joints[static_cast<std::size_t>(i)].velocity, 3.14);
  }
  EXPECT_DOUBLE_EQ(r.joints[1].lower, -2.059);
  EXPECT_DOUBLE_EQ(r.joints[1].upper, 2.0944);
  EXPECT_DOUBLE_EQ(r.joints[0].effort, 50.0);
}

TEST_P(RobotTest, FlangeAtZeroIsDesignsFact) {
  const RobotModel r = load_robot_model(urdf());
  KinematicsData d(r);
  forward_kinematics(r, d, JointVector::Zero(r.dof()));
  const Eigen::Vector3d expected = GetParam() == "xarm7" ? Eigen::Vector3d(0.206, 0, 0.1205) : Eigen::Vector3d(0.207, 0, 0.112);
  EXPECT_LT((d.X_WF.translation() - expected).norm(), 1e-12);
  // Pointing down: the flange z is -z of the base, exactly (the rolls are exact pi/2).
  EXPECT_LT((d.X_WF.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
}

TEST_P(RobotTest, UrdfBrushMatchesTheDefaultBrushSpec) {
  const RobotModel r = load_robot_model(urdf());
  const BrushSpec b = load_brush(kModels, "round_8mm");
  EXPECT_TRUE(r.X_FT.isApprox(b.X_FT(), 1e-15)) << r.X_FT.matrix();
  RobotModel with = r;
  attach_brush(with, load_brush(kModels, "round_8mm_soft"));
  EXPECT_EQ(with.tool_source, "brush:round_8mm_soft");
}

// MuJoCo 2.2 reads the URDF itself (the file's <mujoco><compiler fusestatic="false"/>
// keeps the brush links as bodies); every body frame must agree with ours.
TEST_P(RobotTest, ForwardKinematicsMatchesMujocoOn1000Configurations) {
  install_mujoco_handlers();
  const RobotModel r = load_robot_model(urdf());
  char err[1024] = "";
  mjModel* m = mj_loadXML(urdf().c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  mjData* md = mj_makeData(m);
  ASSERT_EQ(m->nq, r.dof());
  std::vector<int> body(static_cast<std::size_t>(r.dof()) + 1);
  std::vector<int> qadr(static_cast<std::size_t>(r.dof()));
  for (int i = 0; i < r.dof(); ++i) {
    const auto& j = r.joints[static_cast<std::size_t>(i)];
    const int jid = mj_name2id(m, mjOBJ_JOINT, j.name.c_str());
    ASSERT_GE(jid, 0) << j.name;
    qadr[static_cast<std::size_t>(i)] = m->jnt_qposadr[jid];
    body[static_cast<std::size_t>(i) + 1] = mj_name2id(m, mjOBJ_BODY, j.child_link.c_str());
    ASSERT_GE(body[static_cast<std::size_t>(i) + 1], 0) << j.child_link;
  }
  body[0] = mj_name2id(m, mjOBJ_BODY, r.base_link.c_str());
  const int tip = mj_name2id(m, mjOBJ_BODY, "brush_tip");
  ASSERT_GE(tip, 0);

  KinematicsData d(r);
  std::mt19937_64 rng(20261213);
  double worst_p = 0.0, worst_r = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const JointVector q = random_q(r, rng);
    for (int i = 0; i < r.dof(); ++i) md->qpos[qadr[static_cast<std::size_t>(i)]] = q[i];
    mj_kinematics(m, md);
    forward_kinematics(r, d, q);
    const auto check = [&](int b, const Eigen::Isometry3d& X) {
      const Eigen::Vector3d p(md->xpos[3 * b], md->xpos[3 * b + 1], md->xpos[3 * b + 2]);
      Eigen::Matrix3d R;
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) R(a, c) = md->xmat[9 * b + 3 * a + c];
      worst_p = std::max(worst_p, (p - X.translation()).norm());
      worst_r = std::max(worst_r, rotation_angle(R, X.linear()));
    };
    for (int i = 0; i <= r.dof(); ++i) check(body[static_cast<std::size_t>(i)], d.X_WL[static_cast<std::size_t>(i)]);
    check(tip, d.X_WT);
  }
  RecordProperty("worst_position_error_m", std::to_string(worst_p));
  RecordProperty("worst_rotation_error_rad", std::to_string(worst_r));
  std::printf("%s: worst FK difference to MuJoCo over 1000 configurations: %.3g m, %.3g rad\n", GetParam().c_str(),
              worst_p, worst_r);
  EXPECT_LE(worst_p, 1e-9);
  EXPECT_LE(worst_r, 1e-9);
  mj_deleteData(md);
  mj_deleteModel(m);
}

TEST_P(RobotTest, JacobianMatchesCentralDifferences) {
  RobotModel r = load_robot_model(urdf());
  attach_brush(r, load_brush(kModels, "round_8mm"));
  KinematicsData d(r), dp(r), dm(r);
  Jacobian J;
  std::mt19937_64 rng(7);
  constexpr double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const JointVector q = random_q(r, rng);
    forward_kinematics(r, d, q);
    for (const auto point : {JacobianPoint::tcp, JacobianPoint::flange}) {
      jacobian(r, d, J, point);
      ASSERT_EQ(J.cols(), r.dof());
      for (int i = 0; i < r.dof(); ++i) {
        JointVector qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        forward_kinematics(r, dp, qp);
        forward_kinematics(r, dm, qm);
        const auto& Xp = point == JacobianPoint::tcp ? dp.X_WT : dp.X_WF;
        const auto& Xm = point == JacobianPoint::tcp ? dm.X_WT : dm.X_WF;
        const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
        const Eigen::AngleAxisd aa(Xp.linear() * Xm.linear().transpose());
        const Eigen::Vector3d w = aa.axis() * aa.angle() / (2 * h);
        EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-8) << "joint " << i;
        EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-8) << "joint " << i;
      }
    }
  }
}

TEST_P(RobotTest, JacobianMatchesMujocosJacobian) {
  install_mujoco_handlers();
  const RobotModel r = load_robot_model(urdf());
  char err[1024] = "";
  mjModel* m = mj_loadXML(urdf().c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  mjData* md = mj_makeData(m);
  const int tip = mj_name2id(m, mjOBJ_BODY, "brush_tip");
  KinematicsData d(r);
  Jacobian J;
  std::mt19937_64 rng(11);
  std::vector<mjtNum> jp(static_cast<std::size_t>(3 * m->nv)), jr(static_cast<std::size_t>(3 * m->nv));
  for (int k = 0; k < 100; ++k) {
    const JointVector q = random_q(r, rng);
    for (int i = 0; i < r.dof(); ++i) md->qpos[i] = q[i];
    mj_kinematics(m, md);
    mj_comPos(m, md);
    mj_jacBody(m, md, jp.data(), jr.data(), tip);
    forward_kinematics(r, d, q);
    jacobian(r, d, J);
    for (int i = 0; i < r.dof(); ++i)
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(J(a, i), jp[static_cast<std::size_t>(a * m->nv + i)], 1e-12);
        EXPECT_NEAR(J(3 + a, i), jr[static_cast<std::size_t>(a * m->nv + i)], 1e-12);
      }
  }
  mj_deleteData(md);
  mj_deleteModel(m);
}

INSTANTIATE_TEST_SUITE_P(Arms, RobotTest, ::testing::Values("xarm7", "xarm6"));

TEST(RobotModel, MissingUrdfIsAnInputErrorNamingTheFile) {
  try {
    load_robot_model("/no/such/robot.urdf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/robot.urdf"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, CorruptUrdfIsAnInputErrorNamingTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "sfrida_kin_test";
  std::filesystem::create_directories(dir);
  const auto bad = dir / "corrupt.urdf";
  std::ofstream(bad) << "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"revolute\"><parent link=\"a\"/>";
  try {
    load_robot_model(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt.urdf"), std::string::npos) << e.what();
  }
  const auto nolimit = dir / "nolimit.urdf";
  std::ofstream(nolimit) << R"(<robot name="x"><link name="a"/><link name="b"/>
    <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>)";
  EXPECT_THROW(load_robot_model(nolimit), InputError);
}

TEST(Manipulability, IsTheProductOfSingularValuesAndZeroWhenRankDeficient) {
  const RobotModel r = load_robot_model(kModels / "xarm7.urdf");
  KinematicsData d(r);
  Jacobian J;
  std::mt19937_64 rng(13);
  for (int k = 0; k < 20; ++k) {
    forward_kinematics(r, d, random_q(r, rng));
    jacobian(r, d, J);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd{Eigen::MatrixXd(J)};
    EXPECT_NEAR(manipulability(J), svd.singularValues().prod(), 1e-12);
    J.col(1) = J.col(0);  // two identical columns in a 6 x 7 matrix: rank 6 still
    J.col(2) = J.col(0);  // three: rank 5, singular
    EXPECT_LT(manipulability(J), 1e-9);
  }
}

TEST(BrushSpec, FilesRoundTripAndTheReaderIsStrict) {
  for (const char* name : {"round_8mm", "round_8mm_soft", "round_8mm_stiff"}) {
    const BrushSpec b = load_brush(kModels, name);
    EXPECT_EQ(b.name, name);
    EXPECT_EQ(brush_spec_from_json(to_json(b), "x"), b);
    EXPECT_NEAR(b.tcp_offset(), b.ferrule_length + b.tuft_length, 0.0);
  }
  EXPECT_EQ(load_brush(kModels, "round_8mm"), BrushSpec{});  // in-class defaults are the default brush
  auto j = to_json(BrushSpec{});
  j["bristle_colour"] = 1;
  EXPECT_THROW(brush_spec_from_json(j, "b.json"), InputError);
  j = to_json(BrushSpec{});
  j["press_range"] = 0.5;
  try {
    brush_spec_from_json(j, "b.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.json: press_range"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_brush(kModels, "no_such_brush"), InputError);
}

TEST(SceneLayout, FileRoundTripsAndMatchesTheDefaults) {
  const SceneLayout s = read_scene_layout(kModels / "scene.json");
  EXPECT_EQ(scene_layout_from_json(to_json(s), "x"), s);
  const SceneLayout defaults;
  EXPECT_EQ(s.canvas, defaults.canvas);
  EXPECT_EQ(s.table, defaults.table);
  EXPECT_EQ(s.water, defaults.water);
  EXPECT_EQ(s.rag, defaults.rag);
  EXPECT_EQ(s.palette.wells.size(), 12u);
  EXPECT_EQ(s.home_of("xarm7").size(), 7u);
  EXPECT_EQ(s.home_of("xarm6").size(), 6u);
  auto j = to_json(s);
  j["canvas"]["tilt"] = 0.1;
  EXPECT_THROW(scene_layout_from_json(j, "s.json"), InputError);
}

TEST(CanvasPose, ConvertsBetweenCanvasAndWorld) {
  const CanvasPose c;  // the default layout: face up, x of C along -y of W
  const Eigen::Vector3d o = c.to_world(Eigen::Vector3d::Zero());
  EXPECT_LT((o - c.origin_W).norm(), 1e-15);
  EXPECT_LT((c.normal_W() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  const Eigen::Vector3d far = c.to_world(Eigen::Vector3d(c.size.width, c.size.height, 0.0));
  EXPECT_LT((far - Eigen::Vector3d(0.3 + 0.2032, 0.127 - 0.254, 0.005)).norm(), 1e-12);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  CanvasPose tilted = c;
  tilted.rpy = Eigen::Vector3d(0.3, -0.2, 1.0);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    EXPECT_LT((tilted.to_canvas(tilted.to_world(p)) - p).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace sfrida::sim
