#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bodymodels/bvh.h"
#include "bodymodels/internal/test_bodies.h"
#include "bodymodels/lbs.h"
#include "bodymodels/pose_sampler.h"
#include "bodymodels/retarget.h"
#include "core/data_paths.h"
#include "core/error.h"
#include "core/thread_pool.h"

namespace posebench::bodymodels {
namespace {

using internal::TestMakeHumanBody;

const std::vector<MotionClip>& Clips() {
  static const std::vector<MotionClip> clips = [] {
    std::vector<MotionClip> out;
    for (const auto& id : MocapClipIds()) out.push_back(LoadMocapClip(id, TestMakeHumanBody().rig));
    return out;
  }();
  return clips;
}

TEST(Bvh, ReadsTheThreeFilesWithTheirDeclaredFrames) {
  const BvhMotion a = ReadBvhFile(core::RequireDataFile("bvh_01_01"));
  const BvhMotion b = ReadBvhFile(core::RequireDataFile("bvh_01_03"));
  const BvhMotion c = ReadBvhFile(core::RequireDataFile("bvh_boxing_toes"));
  EXPECT_EQ(a.frames.size(), 2752u);
  EXPECT_EQ(b.frames.size(), 4511u);
  EXPECT_EQ(c.frames.size(), 3069u);
  auto with_channels = [](const BvhMotion& m) {
    return std::count_if(m.joints.begin(), m.joints.end(),
                         [](const BvhJoint& j) { return !j.channels.empty(); });
  };
  EXPECT_EQ(with_channels(a), 31);
  EXPECT_EQ(with_channels(c), 21);
  EXPECT_EQ(DetectRetargetMap(a).topology, "cmu31");
  EXPECT_EQ(DetectRetargetMap(c).topology, "boxing21");
  EXPECT_DOUBLE_EQ(c.frame_time_s, 0.01);
}

TEST(Bvh, AnalyticTwoJointChainGivesExpectedPositions) {
  const BvhMotion m = ParseBvh(
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\nJOINT B\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "End Site\n{\nOFFSET 0 2 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n"
      "1 2 3 90 0 0 0 0 0\n",
      "chain.bvh");
  ASSERT_EQ(m.joints.size(), 3u);
  EXPECT_EQ(m.joints[2].name, "B_End");
  const auto p = m.GlobalPositions(0);
  // A rotation of 90 degrees about z maps the y axis onto -x.
  EXPECT_TRUE(p[1].isApprox(Eigen::Vector3d(0, 2, 3), 1e-12));
  EXPECT_TRUE(p[2].isApprox(Eigen::Vector3d(-2, 2, 3), 1e-12));
}

TEST(Bvh, MalformedFilesGiveErrorsNamingFileAndLine) {
  const std::string good =
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\n"
      "Frames: 2\nFrame Time: 0.1\n1 2 3\n4 5 6\n";
  EXPECT_NO_THROW(ParseBvh(good, "good.bvh"));
  const std::pair<std::string, std::string> cases[] = {
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 0\n", "bad.bvh:4"},
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 0 x\n}", "bad.bvh:4"},
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Wrotation\n}", "bad.bvh:5"},
      {good.substr(0, good.size() - 3), "bad.bvh"},
      {good + "7\n", "bad.bvh:12"},
      {"MOTION\n", "bad.bvh:1"},
  };
  for (const auto& [text, where] : cases) {
    try {
      ParseBvh(text, "bad.bvh");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const core::Error& e) {
      EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
      EXPECT_THAT(e.what(), testing::StartsWith(where)) << text;
    }
  }
}

TEST(Retarget, LimbBoneDirectionsFollowTheBvhWithin10Degrees) {
  // Arm and leg bones are aligned exactly (shortest rotation); the torso's bones come from Kabsch
  // fits of several bones at once and are reported, with a looser bound.
  const Rig& rig = TestMakeHumanBody().rig;
  for (const MotionClip& clip : Clips()) {
    double worst_limb_deg = 0.0, worst_torso_deg = 0.0, worst_lateral_deg = 0.0;
    for (size_t f = 0; f < clip.poses.size(); ++f) {
      const auto joints = PoseJoints(rig, clip.poses[f]);
      for (int j = 1; j < kNumJoints; ++j) {
        const int parent = JointParent(j);
        const auto p = static_cast<size_t>(parent), sj = static_cast<size_t>(j);
        const Eigen::Vector3d a = joints[sj] - joints[p];
        const Eigen::Vector3d b = clip.targets_m[f][sj] - clip.targets_m[f][p];
        const double deg = std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
        const bool torso = parent == Index(Joint::kHipCenter) || parent == Index(Joint::kSpine) ||
                           parent == Index(Joint::kShoulderCenter);
        // The hip and clavicle bones' rest directions differ between skeletons (CMU's hips sit
        // below and beside the root, ours beside it), so only the vertical torso bones are held.
        const bool vertical = j == Index(Joint::kSpine) || j == Index(Joint::kShoulderCenter) ||
                              j == Index(Joint::kHead);
        if (!torso)
          worst_limb_deg = std::max(worst_limb_deg, deg);
        else if (vertical)
          worst_torso_deg = std::max(worst_torso_deg, deg);
        else
          worst_lateral_deg = std::max(worst_lateral_deg, deg);
      }
    }
    std::printf(
        "%s: worst limb bone %.3f deg, vertical torso bone %.2f deg, hip/clavicle bone %.2f deg\n",
        clip.name.c_str(), worst_limb_deg, worst_torso_deg, worst_lateral_deg);
    EXPECT_LT(worst_limb_deg, 10.0) << clip.name;
    EXPECT_LT(worst_torso_deg, 30.0) << clip.name;
  }
}

TEST(Retarget, PosingEveryFrameGivesFiniteVerticesAndBoundedEdgeStretch) {
  // Edge stretch of a posed edge: max(l'/l, l/l') >= 1. Pooled over every edge of every frame in
  // a histogram of 0.001-wide bins (stretches >= 11 share the last bin).
  const BodyModel& body = TestMakeHumanBody();
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  for (const auto& t : body.rest_mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = t[static_cast<size_t>(k)], b = t[static_cast<size_t>((k + 1) % 3)];
      if (a < b) edges.emplace_back(a, b);
    }
  constexpr int kBins = 10001;
  struct Stats {
    std::vector<int64_t> histogram = std::vector<int64_t>(kBins, 0);
    std::vector<double> frame_worst;
    int64_t non_finite = 0;
  };
  // Every 8th frame keeps the test short with sanitizers; finiteness of every frame's
  // limb transforms (hence of every vertex, a convex combination of them) is checked for all.
  for (const MotionClip& clip : Clips()) {
    for (const auto& theta : clip.poses) {
      LimbTransforms<double> limbs;
      ForwardKinematics<double>(body.rig.joints_m, theta.data(), &limbs, nullptr);
      for (int j = 0; j < kNumJoints; ++j)
        ASSERT_TRUE(limbs.linear[static_cast<size_t>(j)].allFinite() &&
                    limbs.offset[static_cast<size_t>(j)].allFinite());
    }
    MotionClip sub;
    sub.name = clip.name;
    for (size_t f = 0; f < clip.poses.size(); f += 8) sub.poses.push_back(clip.poses[f]);
    const Stats stats = core::ParallelReduce(
        0, static_cast<int64_t>(sub.poses.size()), 64, Stats{},
        [&](int64_t b, int64_t e) {
          Stats s;
          std::vector<Eigen::Vector3d> posed(body.rest_mesh.num_vertices());
          for (int64_t f = b; f < e; ++f) {
            LimbTransforms<double> limbs;
            ForwardKinematics<double>(body.rig.joints_m, sub.poses[static_cast<size_t>(f)].data(),
                                      &limbs, nullptr);
            for (size_t v = 0; v < posed.size(); ++v) {
              posed[v] = SkinVertex(limbs, body.rest_mesh.positions[v], body.rig.weights[v]);
              s.non_finite += posed[v].allFinite() ? 0 : 1;
            }
            double worst = 1.0;
            for (const auto& [u, w] : edges) {
              const double rest =
                  (body.rest_mesh.positions[u] - body.rest_mesh.positions[w]).cast<double>().norm();
              const double ratio = (posed[u] - posed[w]).norm() / rest;
              const double stretch = std::max(ratio, 1.0 / ratio);
              worst = std::max(worst, stretch);
              ++s.histogram[static_cast<size_t>(
                  std::min<double>(kBins - 1, (stretch - 1.0) * 1000.0))];
            }
            s.frame_worst.push_back(worst);
          }
          return s;
        },
        [](Stats acc, Stats s) {
          for (int i = 0; i < kBins; ++i)
            acc.histogram[static_cast<size_t>(i)] += s.histogram[static_cast<size_t>(i)];
          acc.frame_worst.insert(acc.frame_worst.end(), s.frame_worst.begin(), s.frame_worst.end());
          acc.non_finite += s.non_finite;
          return acc;
        });
    EXPECT_EQ(stats.non_finite, 0) << clip.name;
    ASSERT_EQ(stats.frame_worst.size(), sub.poses.size());
    const int64_t total = static_cast<int64_t>(edges.size() * sub.poses.size());
    int64_t seen = 0;
    int bin = 0;
    while (seen + stats.histogram[static_cast<size_t>(bin)] < total * 99 / 100)
      seen += stats.histogram[static_cast<size_t>(bin++)];
    const double p99 = 1.0 + (bin + 1) * 0.001;
    std::vector<double> worst = stats.frame_worst;
    std::sort(worst.begin(), worst.end());
    std::printf(
        "%s: %zu frames (every 8th), 99th percentile edge stretch %.3f; worst edge per frame: "
        "median %.2f, "
        "99th percentile %.2f, max %.2f\n",
        clip.name.c_str(), sub.poses.size(), p99, worst[worst.size() / 2],
        worst[worst.size() * 99 / 100], worst.back());
    RecordProperty(clip.name + "_p99_edge_stretch", std::to_string(p99));
    EXPECT_LT(p99, 2.0) << clip.name;
    EXPECT_TRUE(std::isfinite(worst.back())) << clip.name;
  }
}

TEST(PoseSampler, KeptFramesAreAtLeast5cmApartAndCoverTheRest) {
  const Rig& rig = TestMakeHumanBody().rig;
  const MotionClip& clip = Clips()[2];
  const std::vector<int> kept = SelectDistinctFrames(rig, clip, 0.05);
  ASSERT_GT(kept.size(), 10u);
  ASSERT_LT(kept.size(), clip.poses.size());
  std::vector<std::array<Eigen::Vector3d, kNumJoints>> joints;
  for (int f : kept) joints.push_back(PoseJoints(rig, clip.poses[static_cast<size_t>(f)]));
  for (size_t i = 0; i < joints.size(); ++i)
    for (size_t j = 0; j < i; ++j) ASSERT_GE(MeanJointDistance(joints[i], joints[j]), 0.05);
  for (size_t f = 0; f < clip.poses.size(); f += 7) {
    const auto p = PoseJoints(rig, clip.poses[f]);
    double nearest = 1e300;
    for (const auto& q : joints) nearest = std::min(nearest, MeanJointDistance(p, q));
    ASSERT_LT(nearest, 0.05) << "frame " << f;
  }
}

TEST(PoseSampler, MirroringReflectsTheJointsAndIsAnInvolution) {
  const Rig& rig = TestMakeHumanBody().rig;
  const PoseVector& theta = Clips()[0].poses[500];
  const PoseVector mirrored = MirrorPose(theta);
  EXPECT_TRUE(MirrorPose(mirrored).isApprox(theta, 1e-15));
  const auto a = PoseJoints(rig, theta);
  const auto b = PoseJoints(rig, mirrored);
  for (int j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector3d reflected =
        a[static_cast<size_t>(MirrorJoint(j))].cwiseProduct(Eigen::Vector3d(-1, 1, 1));
    EXPECT_LT((b[static_cast<size_t>(j)] - reflected).norm(), 1e-5) << JointName(j);
  }
}

TEST(PoseSampler, SameSeedGivesSamePosesForAnyThreadCountAndPerturbationsStayWithinLimits) {
  const Rig& rig = TestMakeHumanBody().rig;
  const MotionClip& clip = Clips()[2];
  std::vector<const MotionClip*> all;
  for (const auto& c : Clips()) all.push_back(&c);
  const JointLimits limits = JointLimitsFromClips(all);
  PoseSamplerOptions options;
  options.seed = 7;
  options.perturbations_per_pose = 2;
  const int previous_threads = core::DefaultThreadCount();
  core::SetDefaultThreadCount(1);
  PoseSamplerSummary summary;
  const auto one = SamplePoses(rig, clip, limits, options, &summary);
  core::SetDefaultThreadCount(2);
  const auto two = SamplePoses(rig, clip, limits, options);
  core::SetDefaultThreadCount(previous_threads);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(summary.samples, summary.distinct_frames * 6);  // (1 + 2 perturbed) x mirrored.
  for (size_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one[i].theta, two[i].theta);
    EXPECT_EQ(one[i].clip, "bvh_boxing_toes");
    for (int j = 1; j < kNumJoints; ++j)
      EXPECT_LE(Eigen::AngleAxisd(JointRotation(one[i].theta, j)).angle(),
                limits[static_cast<size_t>(j)] + 1e-9);
  }
  options.seed = 8;
  const auto other = SamplePoses(rig, clip, limits, options);
  EXPECT_NE(other[1].theta, one[1].theta);
}

}  // namespace
}  // namespace posebench::bodymodels
