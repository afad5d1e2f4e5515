#pragma once
/// The controller's model as the values of the export templates (src/export/templates/): the
/// constant M and body inertias of free bodies, or the joint list of an arm (per joint its origin
/// transform, axis and link inertia; the flange; gravity; rotor inertias; the friction the model
/// compensates). Read from the system through its virtual queries (MechanicalSystem::joint_chain),
/// never by asking which class it is.
#include <string>
#include <vector>

#include "export/c_writer.hpp"
#include "export/templates.hpp"
#include "systems/mechanical_system.hpp"

namespace ofc::exporter {

/// What the exported code models, decided from the system's queries.
enum class ExportedModel { free_bodies, arm_operational, arm_joint };

/// The kind of `model`; std::invalid_argument with the reason when the C implements none of them.
ExportedModel exported_model(const systems::MechanicalSystem& model);

/// Template names and values of the model part (after common.c.in, before the law).
struct ModelPart {
  std::vector<std::string> templates;  ///< e.g. {"chain.c.in", "friction.c.in", "arm_operational.c.in"}
  std::string rates_template;          ///< the baseline's velocity_from_rate and align
  TemplateValues values;
  std::string description;  ///< the system, for the header comment
};

/// The model part of `model` of the given kind. Throws std::invalid_argument with the reason when
/// the C cannot represent the model exactly (the caller turns it into an InputError).
ModelPart model_part(const systems::MechanicalSystem& model, ExportedModel kind, Precision precision);

}  // namespace ofc::exporter
