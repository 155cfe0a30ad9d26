// A small, strict XML reader for Tracker (.trk) projects. Internal to video/.
//
// Supports what XML documents like Tracker's use: the prolog (<?xml ...?>),
// comments, DOCTYPE (skipped), elements with attributes, character data, CDATA
// sections and the predefined and numeric character entities. It does not
// validate against a DTD or resolve external entities (there are none to
// resolve in a .trk). Malformed input throws core::InputError naming the file
// and the line where the problem was found.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace crashlab::video::xml {

struct Element {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::vector<std::unique_ptr<Element>> children;
  std::string text;  // character data and CDATA directly inside, concatenated
  int line = 0;      // 1-based line of the start tag

  // The attribute's value, or nullptr when absent.
  const std::string* Attribute(const std::string& key) const;
};

// Parses a whole document and returns its root element. `source_name` names
// the file in error messages.
std::unique_ptr<Element> Parse(const std::string& text, const std::string& source_name);

}  // namespace crashlab::video::xml
