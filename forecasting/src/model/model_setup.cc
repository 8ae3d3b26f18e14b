#include "motron/model/model_setup.h"

#include "motron/error.h"

namespace motron {

Skeleton amass_smplh22_skeleton() {
  Skeleton s;
  s.name = "amass-smplh22";
  s.joints = {"Hips",        "LeftUpLeg",    "RightUpLeg", "Spine0",       "LeftLeg",
              "RightLeg",    "Spine1",       "LeftFoot",   "RightFoot",    "Spine2",
              "LeftToeBase", "RightToeBase", "Neck",       "LeftShoulder", "RightShoulder",
              "Head",        "LeftArm",      "RightArm",   "LeftElbow",    "RightElbow",
              "LeftHand",    "RightHand"};
  s.parents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
  s.offsets.assign(s.joints.size(), Vec3d::Zero());
  s.is_static.assign(s.joints.size(), false);
  s.infer_mirror_from_names();
  s.validate();
  return s;
}

bool builtin_model_skeleton(const std::string& name, Skeleton* out) {
  if (name == "h36m") {
    *out = h36m_skeleton(false);
  } else if (name == "h36m-dynamic-root") {
    *out = h36m_skeleton(true);
  } else if (name == "amass-smplh22") {
    *out = amass_smplh22_skeleton();
  } else {
    return false;
  }
  return true;
}

NetShape net_shape(const ModelConfig& c, const Skeleton& skeleton) {
  NetShape s;
  s.joints = static_cast<int>(skeleton.dynamic_joints().size());
  s.joint_types = skeleton.num_node_types();
  s.node_type = skeleton.node_types();
  s.position = c.position;
  s.E = c.encoder_hidden;
  s.Bt = c.bottleneck;
  s.Hd = c.decoder_hidden;
  s.O = c.output_size;
  s.Z = c.latent;
  s.velocity_factor = c.effective_velocity_factor();
  s.last_visible_start = c.last_visible_start();
  s.start_mean.assign(c.occluded_start_mean.begin(), c.occluded_start_mean.end());
  s.rotation_noise_scale.assign(c.rotation_noise_scale.begin(), c.rotation_noise_scale.end());
  s.position_noise_scale.assign(c.position_noise_scale.begin(), c.position_noise_scale.end());
  if (s.joints < 1) throw Error("skeleton '" + skeleton.name + "' has no dynamic joint");
  if (!s.start_mean.empty() && s.start_mean.size() != size_t(s.joints) * 4)
    throw Error("model.occluded_start_mean has " + std::to_string(s.start_mean.size()) +
                " numbers, not 4 per node (" + std::to_string(s.joints) + " nodes)");
  validate(s);
  return s;
}

std::vector<TensorBlock> params_to_blocks(const Model<float>& model) {
  std::vector<TensorBlock> out;
  for (const ParamBlock& b : model.layout.blocks) {
    TensorBlock t;
    t.name = b.name;
    for (int d : b.dims) t.shape.push_back(d);
    t.data.assign(model.params.begin() + b.offset, model.params.begin() + b.offset + b.size);
    out.push_back(std::move(t));
  }
  return out;
}

void params_from_blocks(const std::vector<TensorBlock>& blocks, Model<float>* model,
                        const std::string& path) {
  if (blocks.size() != model->layout.blocks.size())
    throw file_error(path, 0,
                     "checkpoint has " + std::to_string(blocks.size()) +
                         " parameter blocks, the configured model " +
                         std::to_string(model->layout.blocks.size()));
  for (const ParamBlock& b : model->layout.blocks) {
    const TensorBlock* t = nullptr;
    for (const TensorBlock& x : blocks)
      if (x.name == b.name) t = &x;
    if (!t) throw file_error(path, 0, "checkpoint lacks parameter block '" + b.name + "'");
    bool same = t->shape.size() == b.dims.size() && t->data.size() == b.size;
    for (size_t i = 0; same && i < b.dims.size(); ++i) same = t->shape[i] == b.dims[i];
    if (!same)
      throw file_error(path, 0,
                       "parameter block '" + b.name +
                           "' has another shape than the "
                           "configured model");
    std::copy(t->data.begin(), t->data.end(), model->params.begin() + b.offset);
  }
}

}  // namespace motron
