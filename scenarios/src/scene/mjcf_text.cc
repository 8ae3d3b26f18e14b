#include "motron/scenarios/scene/mjcf_text.h"

#include <cmath>
#include <sstream>

namespace motron::scenarios {

std::string mjcf_number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string mjcf_vec(const Vec3d& v) {
  return mjcf_number(v.x()) + " " + mjcf_number(v.y()) + " " + mjcf_number(v.z());
}

std::string mjcf_yaw_quat(double yaw) {
  return mjcf_number(std::cos(yaw / 2)) + " 0 0 " + mjcf_number(std::sin(yaw / 2));
}

void append_obstacles(tinyxml2::XMLDocument* doc, tinyxml2::XMLElement* worldbody,
                      const std::vector<ObstacleSpec>& obstacles) {
  for (const ObstacleSpec& o : obstacles) {
    tinyxml2::XMLElement* b = doc->NewElement("body");
    b->SetAttribute("name", ("obstacle/" + o.name).c_str());
    b->SetAttribute("pos", mjcf_vec(o.position).c_str());
    b->SetAttribute("quat", mjcf_yaw_quat(o.yaw).c_str());
    tinyxml2::XMLElement* g = doc->NewElement("geom");
    g->SetAttribute("name", ("obstacle/" + o.name).c_str());
    g->SetAttribute("type", o.shape.c_str());
    const Vec3d& z = o.size;
    const std::string size = o.shape == "sphere"     ? mjcf_number(z.x())
                             : o.shape == "cylinder" ? mjcf_number(z.x()) + " " + mjcf_number(z.z())
                                                     : mjcf_vec(z);
    g->SetAttribute("size", size.c_str());
    g->SetAttribute("contype", "1");
    g->SetAttribute("conaffinity", "1");
    g->SetAttribute("group", "1");
    g->SetAttribute("rgba", "0.55 0.45 0.35 1");
    b->InsertEndChild(g);
    worldbody->InsertEndChild(b);
  }
}

}  // namespace motron::scenarios
