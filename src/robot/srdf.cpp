// Reading the self-collision entries of an SRDF file (srdf.hpp) with TinyXML, which urdfdom
// itself uses.
#include <cdist/error.hpp>
#include <cdist/robot/srdf.hpp>
#include <cdist/text_file.hpp>

#include <tinyxml.h>

#include <utility>

#include "xml_nesting.hpp"

namespace cdist::robot {

namespace {

// The value of a required link attribute, checked against the model's links.
std::string linkAttribute(const TiXmlElement* e, const char* key, const std::string& at, const RobotModel& model) {
  const char* value = e->Attribute(key);
  if (!value || !*value)
    throw Error(ErrorCode::InvalidModel, at + ": <" + std::string(e->Value()) + "> has no " + key + " attribute");
  if (model.linkIndex(value) < 0)
    throw Error(ErrorCode::InvalidModel, at + ": <" + std::string(e->Value()) + "> names link '" + value +
                                             "', which " + model.sourceName() + " does not have");
  return value;
}

}  // namespace

SrdfCollisions parseSrdf(const std::string& xml, const std::string& name, const RobotModel& model) {
  detail::checkXmlNesting(xml, name);
  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error())
    throw Error(ErrorCode::UnreadableFile, detail::xmlParseError(name, doc.ErrorRow(), doc.ErrorDesc()));
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw Error(ErrorCode::UnreadableFile, name + ": no <robot> element (is this an SRDF file?)");
  SrdfCollisions out;
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Value();
    const std::string at = name + ":" + std::to_string(e->Row());
    if (tag == "disable_collisions" || tag == "enable_collisions") {
      auto& list = tag == "disable_collisions" ? out.disabled : out.enabled;
      std::string link1 = linkAttribute(e, "link1", at, model), link2 = linkAttribute(e, "link2", at, model);
      if (link1 == link2)  // a link never collides with itself: such an entry is a mistake in the file
        throw Error(ErrorCode::InvalidModel, at + ": <" + tag + "> names link '" + link1 + "' twice");
      list.emplace_back(std::move(link1), std::move(link2));
    } else if (tag == "disable_default_collisions") {
      out.disabled_default.push_back(linkAttribute(e, "link", at, model));
    }
  }
  return out;
}

SrdfCollisions loadSrdf(const std::string& path, const RobotModel& model) {
  return parseSrdf(readTextFile(path, "SRDF file"), path, model);
}

}  // namespace cdist::robot
