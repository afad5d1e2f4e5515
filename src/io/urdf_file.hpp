#pragma once
/// Reader of URDF robot descriptions (docs/reference/robot.md). urdfdom parses the file; ofc's own
/// kinematics and dynamics (systems/kinematics.hpp, crba.hpp, rnea.hpp) use what is read:
///  - the serial chain of joints from the root link to `tip_link` (the side file's key, default:
///    the only leaf link); revolute and continuous joints move, fixed joints are merged (their
///    transforms into the next joint's origin or the tip, their links' inertials into the moving
///    link they hang from); prismatic, floating and planar joints on the chain are errors;
///  - per joint `<origin xyz rpy>`, `<axis>` (normalised), `<limit lower upper>` (and `effort`, kept
///    beside the chain for a design's torque limit),
///    `<dynamics damping friction>` as viscous and Coulomb friction;
///  - per link `<inertial>`: mass, `<origin>` (the COM and the inertial frame's rotation) and the
///    inertia about the COM in that frame, rotated into the link frame. A link moved by a chain
///    joint without `<inertial>` is an error; geometry (`<visual>`, `<collision>`, meshes) is
///    not needed and not opened.
/// Tags that would change the model but are not used (`<transmission>`, `<mimic>`, `<gazebo>`,
/// `<safety_controller>`, `<calibration>`, links off the chain) are reported in `warnings`.
///
/// The optional side file `<stem>.robot.json` beside `<stem>.urdf` holds what a URDF cannot say:
/// `tip_link`, `gravity`, `drives.reflected_rotor_inertia_joint_side`, `friction` (Fv, Fc, Fs, vs,
/// eps: a number or one per joint; overrides `<dynamics>`), `rest_configuration` (one angle per
/// joint); `name`, `notes`, `sources`, `provenance` are free text.
///
/// Errors are InputError naming the URDF (with the line of the element when known: ofc reads the
/// file with tinyxml2 first, for well-formedness and line numbers) and the link or joint.
#include <string>
#include <vector>

#include "systems/robot_chain.hpp"

namespace ofc::io {

struct UrdfRobot {
  systems::RobotChain chain;
  std::vector<std::string> warnings;  ///< ignored tags and links, one sentence each
  /// Per chain joint, `<limit effort>` [N m] (0: none given). Not part of the model: a design's
  /// torque_limit "model" reads it (io/design_file.cpp).
  std::vector<double> effort;
};

/// True when `path` names a URDF (ends in `.urdf`).
bool is_urdf_path(const std::string& path);

/// The side file of a URDF path: `<stem>.robot.json`.
std::string urdf_side_path(const std::string& urdf_path);

/// Reads the URDF at `path` and its side file if present (throws InputError).
UrdfRobot load_urdf(const std::string& path);

/// The same from text: `xml` came from `file`; `side_json` is the side file's text ("" for none).
UrdfRobot parse_urdf(const std::string& xml, const std::string& file, const std::string& side_json = "",
                     const std::string& side_file = "");

}  // namespace ofc::io
