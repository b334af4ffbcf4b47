# HPP benchmark "romeo-placard" (humanoid-path-planner/hpp_benchmark, 2024/11-28,
# ../shared/data/hpp_benchmark/romeo-placard/script.py): the humanoid Romeo turns the
# hpp_environments placard over, passing it between its hands. Start and goal are the same
# configuration with the placard turned half a turn about its vertical axis, both in the state
# where the left hand holds the placard by its low handle. The three rules leave 3 grasp states
# (the placard is always held), 5 states and 15 edges in HPP's factory
# (tests/io/hpp_examples_test.cpp says how).
#
# Remaining differences from HPP's script, and why:
# - Quasi-static balance: as HPP's script, both feet (the ankle joints) fixed and the centre of
#   mass of the whole robot (addPartialCom on romeo/root_joint) fixed in the left ankle frame,
#   in every state. HPP takes their reference from Romeo's half-sitting configuration with the
#   placard moved; Afford from the initial configuration, the script's standing q_goal, so the
#   feet stand where q_goal puts them (HPP's applyNodeConstraints moves q_init and q_goal onto
#   the half-sitting feet; here they satisfy the balance as given).
# - Hand joints: HPP locks every hand joint at leftHandOpen/rightHandOpen; the URDF makes the
#   finger joints mimic LHand/RHand, so Afford locks LHand and RHand at 1.0 (their open value
#   in the script) and the fingers follow the mimic relation (1.0 for the 1.06 HPP gives).
# - Joint bounds: the script's two setJointBounds calls are stated as written (joint_limits,
#   below; the quaternion pairs [-2, 2] bound nothing, in HPP as here). HPP then clears the
#   joint-bound validation; Afford keeps configurations within them and the URDF limits.
# - Path projection: HPP's "Progressive" projector (step 0.05); Afford's own certified one.
# - Level-set transitions: Afford's factory adds them (the grasps have a free rotation about
#   the handle's z axis); HPP's Python factory does not (the conformance test counts the rest).

name: romeo-placard
summary: Romeo, standing, turns the placard over by passing it from the left hand to the right and back

package_paths: [../../../shared/data]

robots:
  - name: romeo
    urdf: package://example-robot-data/robots/romeo_description/urdf/romeo.urdf
    srdf: package://example-robot-data/robots/romeo_description/srdf/romeo_moveit.srdf
    root_joint: floating

objects:
  - name: placard
    urdf: package://hpp_environments/urdf/placard.urdf
    srdf: package://hpp_environments/srdf/placard.srdf   # handles low and high, no contact

# The script's q_goal, joint by joint (HPP orders joints depth first, children by name), with
# the placard turned half a turn about z ([0, 0, 1, 0]) as in q_init. The hands hold it; both
# ends are projected onto 'romeo/l_hand grasps placard/low' (applyNodeConstraints).
initial:
  romeo: {xyz: [-0.003429678026293006, 7.761615492429529e-05, 0.8333148411182841],
          quaternion: [-0.08000440760954532, 0.06905332841243099, -0.09070086400314036,
                       0.9902546570793265]}
  romeo/LHipYaw: 0.2097693637044623
  romeo/LHipRoll: 0.19739743868699455
  romeo/LHipPitch: -0.6079135018296973
  romeo/LKneePitch: 0.8508704420155889
  romeo/LAnklePitch: -0.39897628829947995
  romeo/LAnkleRoll: -0.05274298289004072
  romeo/RHipYaw: 0.20772797293264825
  romeo/RHipRoll: 0.1846394290733244
  romeo/RHipPitch: -0.49824886682709824
  romeo/RKneePitch: 0.5042013065348324
  romeo/RAnklePitch: -0.16158420369261683
  romeo/RAnkleRoll: -0.039828502509861335
  romeo/TrunkYaw: -0.3827070014985058
  romeo/LShoulderPitch: -0.24118425356319423
  romeo/LShoulderYaw: 1.0157846623463191
  romeo/LElbowRoll: 0.5637424355124602
  romeo/LElbowYaw: -1.3378817283780955
  romeo/LWristRoll: -1.3151786907256797
  romeo/LWristYaw: -0.392409481224193
  romeo/LWristPitch: 0.11332560818107676
  romeo/LHand: 1.0
  romeo/NeckYaw: 0.35936687035487364
  romeo/NeckPitch: -0.32595302056157444
  romeo/HeadPitch: -0.33115291290191723
  romeo/HeadRoll: 0.20387672048126043
  romeo/RShoulderPitch: 0.9007626913161502
  romeo/RShoulderYaw: -0.39038645767349395
  romeo/RElbowRoll: 0.31725226129015516
  romeo/RElbowYaw: 1.5475253831101246
  romeo/RWristRoll: -0.0104572058777634
  romeo/RWristYaw: 0.32681856374063933
  romeo/RWristPitch: 0.24476959944940427
  romeo/RHand: 1.0
  placard: {xyz: [0.412075621240969, 0.020809907186176854, 1.056724788359247],
            quaternion: [0, 0, 1, 0]}

initial_grasps:
  - {gripper: romeo/l_hand, handle: placard/low}
goal_grasps:
  - {gripper: romeo/l_hand, handle: placard/low}

# q_goal: the placard not turned.
goal_configuration:
  placard: {xyz: [0.412075621240969, 0.020809907186176854, 1.056724788359247],
            quaternion: [0, 0, 0, 1]}

# HPP: the hands (lockHands) in every state.
# robot.setJointBounds(...) as the script writes it: (lower, upper) per coordinate.
joint_limits:
  - {joint: romeo/root_joint, bounds: [-1, 1, -1, 1, 0, 2, -2., 2, -2., 2, -2., 2, -2., 2]}
  - {joint: placard/root_joint, bounds: [-1, 1, -1, 1, 0, 1.5, -2., 2, -2., 2, -2., 2, -2., 2]}

locked_joints:
  - {joint: romeo/LHand, value: 1.0}
  - {joint: romeo/RHand, value: 1.0}

# createStaticStabilityConstraint('balance/', 'romeo', leftAnkle, rightAnkle, q) after
# addPartialCom('romeo', ['romeo/root_joint']).
balance:
  robot: romeo
  left_foot: romeo/LAnkleRoll
  right_foot: romeo/RAnkleRoll
  com_of: [romeo/root_joint]

# The script's three rules, grippers (l_hand, r_hand) against handles; "" = holds nothing.
state_rules:
  - {grippers: [romeo/l_hand, romeo/r_hand], handles: [placard/low, ""], allow: true}
  - {grippers: [romeo/l_hand, romeo/r_hand], handles: ["", placard/high], allow: true}
  - {grippers: [romeo/l_hand, romeo/r_hand], handles: [placard/low, placard/high], allow: true}

# setErrorThreshold(2e-4), setMaxIterProjection(40). The start and goal are the script's
# configurations, which the projection onto the grasp moves (the placard by 14 cm: the
# script's q_goal does not hold it exactly; HPP's applyNodeConstraints moves it as well).
projection: {error_threshold: 2.0e-4, max_iterations: 40, tolerance: 0.2}

planner:
  name: mrrt
  time_limit: 300
