#include <algorithm>
#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bodymodels/bvh.h"
#include "bodymodels/internal/test_bodies.h"
#include "bodymodels/lbs.h"
#include "bodymodels/pose_sampler.h"
#include "bodymodels/retarget.h"
#include "core/data_paths.h"
#include "core/error.h"
#include "core/rng.h"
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

TEST(Retarget, BvhGlobalRotationsReproduceTheBvhJointPositions) {
  const BvhMotion motion = ReadBvhFile(core::RequireDataFile("bvh_01_03"));
  for (int f : {0, 1000, 4510}) {
    const auto positions = motion.GlobalPositions(f);
    const auto rotations = BvhGlobalRotations(motion, f);
    for (size_t j = 1; j < motion.joints.size(); ++j) {
      const auto p = static_cast<size_t>(motion.joints[j].parent);
      const Eigen::Vector3d expected = positions[p] + rotations[p] * motion.joints[j].offset;
      ASSERT_LT((positions[j] - expected).norm(), 1e-9) << motion.joints[j].name << " frame " << f;
    }
  }
}

TEST(Retarget, BoneDirectionsFollowTheBvhWithin10Degrees) {
  // Axial bones (all but the four lateral ones) against the BVH's own bone direction; lateral
  // bones (hips, collarbones), whose rest directions are part of each skeleton's shape, against
  // our rest bone turned by the world rotation of the BVH frame carrying that bone (retarget.h).
  // The lateral bones' raw angle to the BVH bone is printed for information only.
  const Rig& rig = TestMakeHumanBody().rig;
  for (const MotionClip& clip : Clips()) {
    const BvhMotion motion = ReadBvhFile(core::RequireDataFile(clip.name));
    const RetargetMap& map = DetectRetargetMap(motion);
    ASSERT_EQ(clip.poses.size(), motion.frames.size());
    std::array<int, kNumJoints> source{}, carrier{};
    for (int j = 0; j < kNumJoints; ++j)
      source[static_cast<size_t>(j)] = motion.FindJoint(map.bvh_joint[static_cast<size_t>(j)]);
    for (int j = 1; j < kNumJoints; ++j)
      carrier[static_cast<size_t>(j)] = BvhBoneFrameJoint(
          motion, source[static_cast<size_t>(JointParent(j))], source[static_cast<size_t>(j)]);
    auto angle_deg = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
    };
    // Per joint with lateral bones: the smallest rotation from our axial bone (Spine, Head) to
    // the BVH's in the rest poses.
    const auto bvh_rest = motion.GlobalPositions(-1);
    std::array<Eigen::Matrix3d, kNumJoints> axial_alignment;
    for (const auto& [joint, axial] : {std::pair(Joint::kHipCenter, Joint::kSpine),
                                       std::pair(Joint::kShoulderCenter, Joint::kHead)}) {
      const auto sj = static_cast<size_t>(Index(joint)), sa = static_cast<size_t>(Index(axial));
      axial_alignment[sj] =
          Eigen::Quaterniond::FromTwoVectors(
              (rig.joints_m[sa] - rig.joints_m[sj]).cast<double>(),
              bvh_rest[static_cast<size_t>(source[sa])] - bvh_rest[static_cast<size_t>(source[sj])])
              .toRotationMatrix();
    }
    std::vector<double> all_deg;
    std::array<double, kNumJoints> worst_deg{};
    double worst_raw_lateral_deg = 0.0, worst_bound_deg = 0.0, worst_clavicle_deg = 0.0;
    int frames_bound_over_10 = 0;
    const int neck = Index(Joint::kShoulderCenter);
    for (size_t f = 0; f < clip.poses.size(); ++f) {
      const auto joints = PoseJoints(rig, clip.poses[f]);
      const auto rotations = BvhGlobalRotations(motion, static_cast<int>(f));
      std::array<Eigen::Vector3d, kNumJoints> targets;
      std::array<double, kNumJoints> deg{};
      for (int j = 1; j < kNumJoints; ++j) {
        const auto p = static_cast<size_t>(JointParent(j)), sj = static_cast<size_t>(j);
        const Eigen::Vector3d ours = joints[sj] - joints[p];
        targets[sj] = clip.targets_m[f][sj] - clip.targets_m[f][p];
        if (IsLateralBone(j)) {
          worst_raw_lateral_deg = std::max(worst_raw_lateral_deg, angle_deg(ours, targets[sj]));
          const Eigen::Vector3d rest = (rig.joints_m[sj] - rig.joints_m[p]).cast<double>();
          targets[sj] = rotations[static_cast<size_t>(carrier[sj])] * axial_alignment[p] * rest;
        }
        deg[sj] = angle_deg(ours, targets[sj]);
        worst_deg[sj] = std::max(worst_deg[sj], deg[sj]);
        all_deg.push_back(deg[sj]);
        ASSERT_LE(deg[sj], 10.0) << clip.name << " frame " << f << " " << JointName(j);
      }
      for (int c : {kClavicleLeft, kClavicleRight})
        worst_clavicle_deg = std::max(
            worst_clavicle_deg,
            JointRotation(clip.poses[f], c).angularDistance(Eigen::Quaterniond::Identity()) *
                180.0 / M_PI);
      // Why θ has clavicle rotations: without them ShoulderCenter's three bones (neck,
      // collarbones) turn together, but the BVH moves its neck and collar joints separately. A
      // rotation keeps the angle between two bones, so one of them would be off by at least half
      // the change of that angle (reported).
      const std::array<int, 3> trio = {Index(Joint::kHead), Index(Joint::kShoulderLeft),
                                       Index(Joint::kShoulderRight)};
      double bound_deg = 0.0;
      for (size_t a = 0; a < trio.size(); ++a) {
        const auto ca = static_cast<size_t>(trio[a]);
        for (size_t b = 0; b < a; ++b) {
          const auto cb = static_cast<size_t>(trio[b]), sn = static_cast<size_t>(neck);
          const double rest_deg = angle_deg((rig.joints_m[ca] - rig.joints_m[sn]).cast<double>(),
                                            (rig.joints_m[cb] - rig.joints_m[sn]).cast<double>());
          bound_deg =
              std::max(bound_deg, 0.5 * std::abs(angle_deg(targets[ca], targets[cb]) - rest_deg));
        }
      }
      worst_bound_deg = std::max(worst_bound_deg, bound_deg);
      frames_bound_over_10 += bound_deg > 10.0 ? 1 : 0;
    }
    std::sort(all_deg.begin(), all_deg.end());
    const double p99 = all_deg[all_deg.size() * 99 / 100];
    std::string per_bone;
    for (int j = 1; j < kNumJoints; ++j)
      per_bone += core::StrCat(" ", JointName(j), "=",
                               std::round(worst_deg[static_cast<size_t>(j)] * 100.0) / 100.0);
    std::printf(
        "%s: %zu frames x 19 bones, bone direction error max %.2f deg, 99th percentile %.2f deg; "
        "largest clavicle rotation %.1f deg; without clavicle rotations ShoulderCenter's bones "
        "would be off by up to %.2f deg at least (%d frames over 10 deg); lateral bones' raw angle "
        "to the BVH bone (shape included) max %.1f deg\n  worst per bone (deg):%s\n",
        clip.name.c_str(), clip.poses.size(), all_deg.back(), p99, worst_clavicle_deg,
        worst_bound_deg, frames_bound_over_10, worst_raw_lateral_deg, per_bone.c_str());
    RecordProperty(clip.name + "_max_bone_deg", std::to_string(all_deg.back()));
    RecordProperty(clip.name + "_p99_bone_deg", std::to_string(p99));
  }
}

TEST(Retarget, PosingEveryFrameGivesFiniteVerticesAndBoundedEdgeStretch) {
  // Edge stretch of a posed edge: max(l'/l, l/l') >= 1. Pooled over every edge of every frame in
  // a histogram of 0.001-wide bins (stretches >= 11 share the last bin); a second histogram holds
  // the collar region (edges with a vertex weighted > 0.1 to ShoulderCenter's limb, whose skin
  // does not follow the clavicle rotations, lbs.h).
  const BodyModel& body = TestMakeHumanBody();
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  std::vector<bool> collar;
  auto collar_weight = [&](uint32_t v) {
    float w = 0.0f;
    for (int k = 0; k < kMaxInfluences; ++k)
      if (body.rig.weights[v].joints[static_cast<size_t>(k)] == Index(Joint::kShoulderCenter))
        w = body.rig.weights[v].weights[static_cast<size_t>(k)];
    return w;
  };
  for (const auto& t : body.rest_mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = t[static_cast<size_t>(k)], b = t[static_cast<size_t>((k + 1) % 3)];
      if (a < b) {
        edges.emplace_back(a, b);
        collar.push_back(std::max(collar_weight(a), collar_weight(b)) > 0.1f);
      }
    }
  const auto collar_edges = static_cast<int64_t>(std::count(collar.begin(), collar.end(), true));
  ASSERT_GT(collar_edges, 1000);
  constexpr int kBins = 10001;
  struct Stats {
    std::vector<int64_t> histogram = std::vector<int64_t>(kBins, 0);
    std::vector<int64_t> collar_histogram = std::vector<int64_t>(kBins, 0);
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
            for (size_t i = 0; i < edges.size(); ++i) {
              const auto [u, w] = edges[i];
              const double rest =
                  (body.rest_mesh.positions[u] - body.rest_mesh.positions[w]).cast<double>().norm();
              const double ratio = (posed[u] - posed[w]).norm() / rest;
              const double stretch = std::max(ratio, 1.0 / ratio);
              worst = std::max(worst, stretch);
              const auto bin =
                  static_cast<size_t>(std::min<double>(kBins - 1, (stretch - 1.0) * 1000.0));
              ++s.histogram[bin];
              if (collar[i]) ++s.collar_histogram[bin];
            }
            s.frame_worst.push_back(worst);
          }
          return s;
        },
        [](Stats acc, Stats s) {
          for (int i = 0; i < kBins; ++i) {
            acc.histogram[static_cast<size_t>(i)] += s.histogram[static_cast<size_t>(i)];
            acc.collar_histogram[static_cast<size_t>(i)] +=
                s.collar_histogram[static_cast<size_t>(i)];
          }
          acc.frame_worst.insert(acc.frame_worst.end(), s.frame_worst.begin(), s.frame_worst.end());
          acc.non_finite += s.non_finite;
          return acc;
        });
    EXPECT_EQ(stats.non_finite, 0) << clip.name;
    ASSERT_EQ(stats.frame_worst.size(), sub.poses.size());
    auto percentile99 = [&](const std::vector<int64_t>& histogram, int64_t total) {
      int64_t seen = 0;
      int bin = 0;
      while (seen + histogram[static_cast<size_t>(bin)] < total * 99 / 100)
        seen += histogram[static_cast<size_t>(bin++)];
      return 1.0 + (bin + 1) * 0.001;
    };
    const auto frames = static_cast<int64_t>(sub.poses.size());
    const double p99 = percentile99(stats.histogram, static_cast<int64_t>(edges.size()) * frames);
    const double collar_p99 = percentile99(stats.collar_histogram, collar_edges * frames);
    std::vector<double> worst = stats.frame_worst;
    std::sort(worst.begin(), worst.end());
    std::printf(
        "%s: %zu frames (every 8th), 99th percentile edge stretch %.3f (collar region, %lld "
        "edges: %.3f); worst edge per frame: median %.2f, 99th percentile %.2f, max %.2f\n",
        clip.name.c_str(), sub.poses.size(), p99, static_cast<long long>(collar_edges), collar_p99,
        worst[worst.size() / 2], worst[worst.size() * 99 / 100], worst.back());
    RecordProperty(clip.name + "_p99_edge_stretch", std::to_string(p99));
    EXPECT_LT(p99, 2.0) << clip.name;
    EXPECT_LT(collar_p99, 2.0) << clip.name;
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
  // The clavicles swap sides (and the frame has them turned, so the joint check below covers them).
  const Eigen::Quaterniond right = JointRotation(theta, kClavicleRight);
  EXPECT_GT(right.angularDistance(Eigen::Quaterniond::Identity()), 1e-3);
  EXPECT_LT(JointRotation(mirrored, kClavicleLeft)
                .angularDistance(Eigen::Quaterniond(right.w(), right.x(), -right.y(), -right.z())),
            1e-12);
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
  options.perturbation_deg = 30.0;  // Large, so that clamping happens often.
  const int previous_threads = core::DefaultThreadCount();
  core::SetDefaultThreadCount(1);
  PoseSamplerSummary summary;
  const auto one = SamplePoses(rig, clip, limits, options, &summary);
  core::SetDefaultThreadCount(2);
  const auto two = SamplePoses(rig, clip, limits, options);
  core::SetDefaultThreadCount(previous_threads);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(summary.samples, summary.distinct_frames * 6);  // (1 + 2 perturbed) x mirrored.
  int64_t perturbed_joints = 0, changed_joints = 0;
  for (size_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one[i].theta, two[i].theta);
    EXPECT_EQ(one[i].clip, "bvh_boxing_toes");
    if (one[i].perturbation < 0) continue;
    for (int j = 1; j < kNumPoseRotations; ++j) {
      ASSERT_TRUE(WithinJointLimits(limits, j, JointRotation(one[i].theta, j), 1e-6))
          << "sample " << i << " " << PoseRotationName(j);
      if (one[i].mirrored) continue;
      ++perturbed_joints;
      changed_joints += JointRotation(one[i].theta, j)
                            .angularDistance(JointRotation(
                                clip.poses[static_cast<size_t>(one[i].frame)], j)) > 1e-9;
    }
  }
  EXPECT_GT(changed_joints, perturbed_joints / 2);  // Perturbations do change the poses.
  // The limits lie within the anatomical table.
  for (int j = 1; j < kNumPoseRotations; ++j) {
    const JointRange& r = limits[static_cast<size_t>(j)];
    const JointRange& a = AnatomicalJointLimits()[static_cast<size_t>(j)];
    EXPECT_GE(r.min.flex_deg, a.min.flex_deg);
    EXPECT_LE(r.max.flex_deg, a.max.flex_deg);
    EXPECT_GE(r.min.abduct_deg, a.min.abduct_deg);
    EXPECT_LE(r.max.abduct_deg, a.max.abduct_deg);
    EXPECT_GE(r.min.twist_deg, a.min.twist_deg);
    EXPECT_LE(r.max.twist_deg, a.max.twist_deg);
  }
  options.seed = 8;
  const auto other = SamplePoses(rig, clip, limits, options);
  EXPECT_NE(other[1].theta, one[1].theta);
}

TEST(JointLimits, AnglesRoundTripMirrorAndClampIntoTheAnatomicalRanges) {
  const JointLimits& limits = AnatomicalJointLimits();
  // Knee: 30 degrees of hyperextension, 25 of sideways bend and 60 of twist are clamped to
  // the table's -5 / 15 / 20.
  const int knee = Index(Joint::kKneeLeft);
  const Eigen::Quaterniond bad = ComposeJointRotation(knee, {-30.0, 25.0, 60.0});
  EXPECT_FALSE(WithinJointLimits(limits, knee, bad));
  const JointAngles clamped = DecomposeJointRotation(knee, ClampJointRotation(limits, knee, bad));
  EXPECT_NEAR(clamped.flex_deg, -5.0, 1e-9);
  EXPECT_NEAR(clamped.abduct_deg, 15.0, 1e-9);
  EXPECT_NEAR(clamped.twist_deg, 20.0, 1e-9);
  // Knee flexion of 90 degrees swings the shin backwards (-z); a left hip abduction moves the
  // knee outwards (+x); shoulder flexion lifts the arm forwards (+z).
  const Eigen::Vector3d shin = ComposeJointRotation(knee, {90.0, 0.0, 0.0}) * LimitedBoneAxis(knee);
  EXPECT_LT(shin.z(), -0.99);
  const int hip = Index(Joint::kHipLeft);
  EXPECT_GT((ComposeJointRotation(hip, {0.0, 30.0, 0.0}) * LimitedBoneAxis(hip)).x(), 0.49);
  const int shoulder = Index(Joint::kShoulderLeft);
  EXPECT_GT((ComposeJointRotation(shoulder, {-60.0, 0.0, 0.0}) * LimitedBoneAxis(shoulder)).z(),
            0.8);
  // Clavicle elevation lifts the collarbone's outer end, positive flex (retraction) moves it
  // backwards; the right clavicle mirrors.
  EXPECT_NEAR(
      (ComposeJointRotation(kClavicleLeft, {0.0, 30.0, 0.0}) * LimitedBoneAxis(kClavicleLeft)).y(),
      0.5, 1e-12);
  EXPECT_NEAR(
      (ComposeJointRotation(kClavicleRight, {0.0, 30.0, 0.0}) * LimitedBoneAxis(kClavicleRight))
          .y(),
      0.5, 1e-12);
  EXPECT_NEAR(
      (ComposeJointRotation(kClavicleLeft, {30.0, 0.0, 0.0}) * LimitedBoneAxis(kClavicleLeft)).z(),
      -0.5, 1e-12);
  // Random rotations: decomposition and composition are inverse, right joints measure their
  // mirror image, and clamping is idempotent and lands within the limits.
  core::Rng rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    const int j =
        1 + static_cast<int>(rng.UniformInt(static_cast<uint32_t>(kNumPoseRotations - 1)));
    Eigen::Vector3d axis(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    if (axis.norm() < 1e-3) continue;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(rng.Uniform(0.0, 3.0), axis.normalized()));
    ASSERT_LT(ComposeJointRotation(j, DecomposeJointRotation(j, q)).angularDistance(q), 1e-9);
    const JointAngles a = DecomposeJointRotation(j, q);
    const JointAngles m = DecomposeJointRotation(MirrorPoseRotation(j),
                                                 Eigen::Quaterniond(q.w(), q.x(), -q.y(), -q.z()));
    if (MirrorPoseRotation(j) != j) {
      EXPECT_NEAR(a.flex_deg, m.flex_deg, 1e-9);
      EXPECT_NEAR(a.abduct_deg, m.abduct_deg, 1e-9);
      EXPECT_NEAR(a.twist_deg, m.twist_deg, 1e-9);
    }
    const Eigen::Quaterniond c = ClampJointRotation(limits, j, q);
    ASSERT_TRUE(WithinJointLimits(limits, j, c, 1e-6)) << PoseRotationName(j);
    ASSERT_LT(ClampJointRotation(limits, j, c).angularDistance(c), 1e-9);
  }
}

TEST(JointLimits, MostRetargetedMocapFramesLieWithinTheAnatomicalRanges) {
  // A check of the table's signs and of the retargeting: the mocap itself is anatomically valid.
  const JointLimits& limits = AnatomicalJointLimits();
  std::array<int64_t, kNumPoseRotations> inside{};
  int64_t frames = 0;
  for (const MotionClip& clip : Clips()) {
    for (const auto& theta : clip.poses)
      for (int j = 1; j < kNumPoseRotations; ++j)
        inside[static_cast<size_t>(j)] +=
            WithinJointLimits(limits, j, JointRotation(theta, j), 0.0);
    frames += static_cast<int64_t>(clip.poses.size());
  }
  std::string line;
  for (int j = 1; j < kNumPoseRotations; ++j) {
    const double fraction = static_cast<double>(inside[static_cast<size_t>(j)]) / frames;
    line += core::StrCat(" ", PoseRotationName(j), "=", std::round(fraction * 1000.0) / 10.0, "%");
    EXPECT_GE(fraction, 0.90) << PoseRotationName(j);
  }
  std::printf("mocap frames within the anatomical limits per joint:%s\n", line.c_str());
}

}  // namespace
}  // namespace posebench::bodymodels
