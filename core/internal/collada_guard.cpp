#include "core/internal/collada_guard.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <map>
#include <optional>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/internal/one_line.h"
#include "core/internal/zip_entries.h"

namespace posebench::core::internal {
namespace {

// Debian's assimp 5.2.5 reads Collada index lists (<p>, <vcount>, <v>) with a loop that stops only
// at the end of the text and does not advance on a character that is neither a digit nor a space,
// so one stray byte in a <p> grows a vector until memory runs out (found by fuzzing,
// docs/fuzzing.md, findings 11 and 12). It also sizes vectors by the file's `count`, `offset` and
// <vcount> values before reading the data they describe. CheckColladaDocument scans the XML once
// (no tree, no allocation per element beyond a few counters) and refuses, before assimp sees the
// file:
//  - an index list (<p>, <vcount>, <v>, <h>) holding anything but decimal integers below 2^31
//    separated by spaces, or any markup (comment, CDATA) inside it or inside a data array;
//  - a `count`, `offset` or `stride` attribute of an array, accessor, primitive or
//    <vertex_weights> (or an <input> `offset` in them) that is not an integer in 0..2^31-1;
//  - a data array (<float_array>, <int_array>, <Name_array>, ...) whose `count` exceeds the values
//    it holds (assimp refuses these too, but only after reserving `count` entries);
//  - a primitive whose declared indices (3 x count for <triangles>, 2 x count for <lines>, the sum
//  of
//    <vcount> for <polylist>, times the number of inputs) exceed the indices of its <p> elements
//    (twice that for <lines>, which SketchUp writes with a wrong count and assimp accepts), or
//    whose `count` exceeds the values of its <vcount>;
//  - a <vertex_weights> whose `count` exceeds its <vcount> values, or whose <vcount> sum exceeds
//    half the values of its <v> (one joint and one weight index per influence);
//  - an accessor that reads past the data array it names: offset + (count - 1) x stride + the
//    width of its params (16 for float4x4) must not exceed the array's count.
// Every valid Collada file of assimp-testmodels passes (core/mesh_io_test.cpp).
class ColladaCheck {
 public:
  ColladaCheck(std::string text, std::string where)
      : text_(std::move(text)), where_(std::move(where)) {
    // assimp removes every NUL byte before parsing (which is how it reads UTF-16 files); so do we.
    text_.erase(std::remove(text_.begin(), text_.end(), '\0'), text_.end());
  }

  void Run() {
    size_t pos = 0;
    while ((pos = text_.find('<', pos)) != std::string::npos) pos = Markup(pos);
    for (const Element& element : stack_) {  // Unclosed at the end (the XML parser refuses that).
      if (element.group >= 0) CheckGroup(groups_[element.group]);
    }
    for (const Accessor& accessor : accessors_) {
      CheckAccessor(accessor);
      if (!accessor.owner.empty()) source_counts_.emplace(accessor.owner, accessor.count);
    }
    for (const Group& group : groups_) CheckSkin(group);
  }

 private:
  struct Group {  // A primitive (<triangles>, <polylist>, ...) or <vertex_weights>.
    std::string name;
    size_t pos = 0;
    uint64_t count = 0;
    uint64_t max_offset = 0;
    uint64_t p_values = 0, vcount_values = 0, vcount_sum = 0, v_values = 0;
    bool has_vcount = false;
    // <vertex_weights> of a <skin>: the skinned geometry, the JOINT and WEIGHT sources, and the
    // largest joint and weight index of its <v> (assimp reads <v> as joint, weight pairs).
    std::string skin_geometry, joint_source, weight_source;
    uint64_t max_joint = 0, max_weight = 0;
    bool any_pair = false;
  };
  struct Accessor {
    size_t pos = 0;
    std::string source;
    uint64_t count = 0, offset = 0, stride = 1, width = 0;
    std::string owner;  // The <source> it is in.
  };
  struct Element {
    std::string name;
    int group = -1;     // Index into groups_ when this element is a group.
    int accessor = -1;  // Index into accessors_ when this element is an accessor.
    std::string id;     // <source> and <geometry>: its id; <skin>: its geometry.
  };

  static constexpr uint64_t kMaxValue = (uint64_t{1} << 31) - 1;

  [[noreturn]] void Fail(size_t pos, std::string_view what) const {
    const auto line =
        1 + std::count(text_.begin(), text_.begin() + static_cast<ptrdiff_t>(pos), '\n');
    throw Error::BadInput(StrCat(where_, ":", line), StrCat("bad Collada file: ", what));
  }

  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

  // `digits` as a decimal number of at most 10 digits, nothing else; false otherwise.
  static bool ParseDecimal(std::string_view digits, uint64_t* value) {
    bool ok = !digits.empty() && digits.size() <= 10;
    uint64_t result = 0;
    for (const char c : digits) {
      ok = ok && c >= '0' && c <= '9';
      if (ok) result = result * 10 + static_cast<uint64_t>(c - '0');
    }
    *value = result;
    return ok;
  }

  // Handles the markup starting at text_[lt] == '<'; returns the position after it.
  size_t Markup(size_t lt) {
    auto skip_to = [&](std::string_view end) {
      const size_t found = text_.find(end, lt);
      return found == std::string::npos ? text_.size() : found + end.size();
    };
    if (text_.compare(lt, 4, "<!--") == 0) return skip_to("-->");
    if (text_.compare(lt, 9, "<![CDATA[") == 0) return skip_to("]]>");
    if (text_.compare(lt, 2, "<?") == 0) return skip_to("?>");
    if (text_.compare(lt, 2, "<!") == 0) return skip_to(">");
    const bool closing = text_.compare(lt, 2, "</") == 0;
    size_t pos = lt + (closing ? 2 : 1);
    const size_t name_end = text_.find_first_of(" \t\r\n/>", pos);
    if (name_end == std::string::npos)
      return text_.size();  // Truncated: the XML parser refuses it.
    const std::string name = text_.substr(pos, name_end - pos);
    pos = name_end;
    if (closing) {
      const size_t gt = text_.find('>', pos);
      Close(name);
      return gt == std::string::npos ? text_.size() : gt + 1;
    }
    std::map<std::string, std::string, std::less<>> attributes;
    bool empty_element = false;
    for (;;) {
      while (pos < text_.size() && IsSpace(text_[pos])) ++pos;
      if (pos >= text_.size()) return text_.size();
      if (text_[pos] == '>') break;
      if (text_.compare(pos, 2, "/>") == 0) {
        empty_element = true;
        ++pos;
        break;
      }
      const size_t eq = text_.find('=', pos);
      if (eq == std::string::npos) return text_.size();
      std::string key = text_.substr(pos, eq - pos);
      while (!key.empty() && IsSpace(key.back())) key.pop_back();
      pos = eq + 1;
      while (pos < text_.size() && IsSpace(text_[pos])) ++pos;
      if (pos >= text_.size() || (text_[pos] != '"' && text_[pos] != '\'')) {
        Fail(lt, StrCat("malformed attribute in <", OneLine(name.substr(0, 40)), ">"));
      }
      const size_t close = text_.find(text_[pos], pos + 1);
      if (close == std::string::npos) return text_.size();
      attributes[key] = text_.substr(pos + 1, close - pos - 1);
      pos = close + 1;
    }
    Open(name, lt, attributes);
    const size_t after = pos + 1;
    if (empty_element) {
      Close(name);
      return after;
    }
    if (IsIndexList(name) || IsArray(name)) return Text(name, lt, after);
    return after;
  }

  static bool IsIndexList(std::string_view name) {
    return name == "p" || name == "vcount" || name == "v" || name == "h";
  }
  static bool IsArray(std::string_view name) {
    return name == "float_array" || name == "int_array" || name == "Name_array" ||
           name == "IDREF_array" || name == "SIDREF_array" || name == "bool_array" ||
           name == "token_array";
  }
  static bool IsPrimitive(std::string_view name) {
    return name == "triangles" || name == "polylist" || name == "polygons" || name == "lines" ||
           name == "linestrips" || name == "trifans" || name == "tristrips";
  }

  // The integer attribute `key` of <element> (absent: `fallback`), in 0..2^31-1.
  uint64_t Integer(const std::map<std::string, std::string, std::less<>>& attributes,
                   std::string_view key, std::string_view element, size_t pos, uint64_t fallback) {
    const auto it = attributes.find(key);
    if (it == attributes.end()) return fallback;
    std::string_view value = it->second;
    while (!value.empty() && IsSpace(value.front())) value.remove_prefix(1);
    while (!value.empty() && IsSpace(value.back())) value.remove_suffix(1);
    uint64_t result = 0;
    const bool ok = ParseDecimal(value, &result);
    if (!ok || result > kMaxValue) {
      Fail(pos, StrCat("attribute ", key, " of <", element, "> is '",
                       OneLine(it->second.substr(0, 40)), "', not an integer in 0..2147483647"));
    }
    return result;
  }

  void Open(const std::string& name, size_t pos,
            const std::map<std::string, std::string, std::less<>>& attributes) {
    Element element;
    element.name = name;
    Group* parent =
        !stack_.empty() && stack_.back().group >= 0 ? &groups_[stack_.back().group] : nullptr;
    auto attribute = [&](std::string_view key) {
      const auto it = attributes.find(key);
      return it == attributes.end() ? std::string() : it->second;
    };
    auto reference = [&](std::string_view key) {  // "#id" -> "id"
      const std::string value = attribute(key);
      return !value.empty() && value[0] == '#' ? value.substr(1) : std::string();
    };
    if (name == "source" || name == "geometry") element.id = attribute("id");
    if (name == "skin") element.id = reference("source");
    if (IsPrimitive(name) || name == "vertex_weights") {
      Group group;
      group.name = name;
      group.pos = pos;
      group.count = Integer(attributes, "count", name, pos, 0);
      if (name == "vertex_weights" && !stack_.empty() && stack_.back().name == "skin")
        group.skin_geometry = stack_.back().id;
      element.group = static_cast<int>(groups_.size());
      groups_.push_back(group);
    } else if (name == "vcount" && parent != nullptr) {
      parent->has_vcount = true;  // assimp reserves `count` values even for an empty <vcount>.
    } else if (name == "input" && parent != nullptr) {
      parent->max_offset =
          std::max(parent->max_offset, Integer(attributes, "offset", name, pos, 0));
      if (attribute("semantic") == "JOINT") parent->joint_source = reference("source");
      if (attribute("semantic") == "WEIGHT") parent->weight_source = reference("source");
    } else if (name == "input" && !stack_.empty() && stack_.back().name == "vertices" &&
               attribute("semantic") == "POSITION") {
      const Element* geometry = Enclosing("geometry");
      if (geometry != nullptr) geometry_positions_[geometry->id] = reference("source");
    } else if (IsArray(name)) {
      pending_array_count_ = Integer(attributes, "count", name, pos, 0);
      const auto id = attributes.find("id");
      pending_array_id_ = id == attributes.end() ? std::string() : id->second;
    } else if (name == "accessor") {
      Accessor accessor;
      accessor.pos = pos;
      const auto source = attributes.find("source");
      if (source != attributes.end() && !source->second.empty() && source->second[0] == '#')
        accessor.source = source->second.substr(1);
      accessor.count = Integer(attributes, "count", name, pos, 0);
      accessor.offset = Integer(attributes, "offset", name, pos, 0);
      accessor.stride = Integer(attributes, "stride", name, pos, 1);
      if (const Element* owner = Enclosing("source")) accessor.owner = owner->id;
      element.accessor = static_cast<int>(accessors_.size());
      accessors_.push_back(accessor);
    } else if (name == "param" && !stack_.empty() && stack_.back().accessor >= 0) {
      const auto type = attributes.find("type");
      accessors_[stack_.back().accessor].width +=
          type != attributes.end() && type->second == "float4x4" ? 16 : 1;
    }
    stack_.push_back(std::move(element));
  }

  void Close(const std::string& name) {
    // Unbalanced markup is the XML parser's to refuse; pop to the matching element if there is one.
    auto it = std::find_if(stack_.rbegin(), stack_.rend(),
                           [&](const Element& e) { return e.name == name; });
    if (it == stack_.rend()) return;
    const size_t keep = static_cast<size_t>(stack_.rend() - it) - 1;
    for (size_t i = stack_.size(); i-- > keep;) {
      if (stack_[i].group >= 0) CheckGroup(groups_[stack_[i].group]);
    }
    stack_.resize(keep);
  }

  // The text of an index list or data array, up to its end tag; returns the position after it.
  size_t Text(const std::string& name, size_t lt, size_t begin) {
    const size_t end = text_.find('<', begin);
    if (end == std::string::npos) return text_.size();
    if (text_.compare(end, 2 + name.size(), "</" + name) != 0)
      Fail(lt, StrCat("markup inside <", name, ">"));
    const std::string_view body(text_.data() + begin, end - begin);
    // first_max: largest of the 1st, 3rd, ... values; second_max: of the 2nd, 4th, ...
    uint64_t values = 0, sum = 0, first_max = 0, second_max = 0;
    const bool index_list = IsIndexList(name);
    for (size_t i = 0; i < body.size();) {
      if (IsSpace(body[i])) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j < body.size() && !IsSpace(body[j])) ++j;
      const std::string_view token = body.substr(i, j - i);
      ++values;
      if (index_list) {
        const std::string_view digits =
            token[0] == '-' || token[0] == '+' ? token.substr(1) : token;
        uint64_t value = 0;
        const bool ok = ParseDecimal(digits, &value);
        if (!ok || value > kMaxValue) {
          Fail(begin + i,
               StrCat("<", name, "> holds '", OneLine(token.substr(0, 40)), "', not an index"));
        }
        if (token[0] != '-') {
          sum += value;
          uint64_t& max = values % 2 == 1 ? first_max : second_max;
          max = std::max(max, value);
        }
      }
      i = j;
    }
    Group* parent = stack_.size() >= 2 && stack_[stack_.size() - 2].group >= 0
                        ? &groups_[stack_[stack_.size() - 2].group]
                        : nullptr;
    if (parent != nullptr && name == "p") parent->p_values += values;
    if (parent != nullptr && name == "vcount") {
      parent->vcount_values += values;
      parent->vcount_sum += sum;
    }
    if (parent != nullptr && name == "v") {
      parent->v_values += values;
      parent->max_joint = std::max(parent->max_joint, first_max);
      parent->max_weight = std::max(parent->max_weight, second_max);
      parent->any_pair = parent->any_pair || values >= 2;
    }
    if (IsArray(name)) {
      if (pending_array_count_ > values) {
        Fail(lt,
             StrCat("<", name, " count=\"", pending_array_count_, "\"> holds ", values, " values"));
      }
      if (!pending_array_id_.empty()) arrays_[pending_array_id_] = pending_array_count_;
    }
    Close(name);
    return text_.find('>', end) == std::string::npos ? text_.size() : text_.find('>', end) + 1;
  }

  void CheckGroup(const Group& group) {
    const std::string element = StrCat("<", group.name, " count=\"", group.count, "\">");
    if (group.name == "vertex_weights") {
      if (group.count > group.vcount_values)
        Fail(group.pos, StrCat(element, " has ", group.vcount_values, " <vcount> values"));
      if (group.vcount_sum > group.v_values / 2) {
        Fail(group.pos, StrCat(element, ": its <vcount> adds up to ", group.vcount_sum,
                               " influences but <v> holds ", group.v_values, " indices"));
      }
      return;
    }
    if (group.has_vcount && group.count > group.vcount_values)
      Fail(group.pos, StrCat(element, " has ", group.vcount_values, " <vcount> values"));
    uint64_t corners = 0;
    if (group.name == "triangles") corners = 3 * group.count;
    if (group.name == "lines") corners = 2 * group.count;
    if (group.name == "polylist") corners = group.vcount_sum;
    const uint64_t inputs = group.max_offset + 1;
    const uint64_t limit = group.name == "lines" ? 2 * group.p_values : group.p_values;
    // corners <= 2^35 and inputs <= 2^31: no overflow in uint64.
    if (corners > 0 && corners * inputs > limit) {
      Fail(group.pos, StrCat(element, " with ", inputs, " inputs declares ", corners * inputs,
                             " indices but its <p> elements hold ", group.p_values));
    }
  }

  const Element* Enclosing(std::string_view name) const {
    for (auto it = stack_.rbegin(); it != stack_.rend(); ++it) {
      if (it->name == name) return &*it;
    }
    return nullptr;
  }

  // assimp indexes a skin's per-vertex weight counts by the skinned mesh's position index, and
  // the joints and weights by the pairs of <v>, unchecked: a <vertex_weights count> below the
  // mesh's positions read past the counts (SEGV, found by fuzzing). Checked when the sources
  // resolve in this document.
  void CheckSkin(const Group& group) const {
    if (group.name != "vertex_weights") return;
    const std::string element = StrCat("<vertex_weights count=\"", group.count, "\">");
    auto count_of = [&](const std::string& source) -> std::optional<uint64_t> {
      const auto it = source_counts_.find(source);
      if (it == source_counts_.end()) return std::nullopt;
      return it->second;
    };
    if (const auto positions = geometry_positions_.find(group.skin_geometry);
        positions != geometry_positions_.end()) {
      if (const auto vertices = count_of(positions->second); vertices && group.count < *vertices) {
        Fail(group.pos,
             StrCat(element, " has fewer entries than the ", *vertices, " positions of geometry '",
                    OneLine(group.skin_geometry.substr(0, 60)), "'"));
      }
    }
    if (!group.any_pair) return;
    if (const auto joints = count_of(group.joint_source); joints && group.max_joint >= *joints)
      Fail(group.pos, StrCat(element, ": <v> names joint ", group.max_joint, " of ", *joints));
    if (const auto weights = count_of(group.weight_source); weights && group.max_weight >= *weights)
      Fail(group.pos, StrCat(element, ": <v> names weight ", group.max_weight, " of ", *weights));
  }

  void CheckAccessor(const Accessor& accessor) const {
    const auto it = arrays_.find(accessor.source);
    if (it == arrays_.end() || accessor.count == 0) return;  // Unresolved: assimp refuses it.
    const uint64_t needed = accessor.offset + (accessor.count - 1) * accessor.stride +
                            std::max<uint64_t>(accessor.width, 1);
    if (needed > it->second) {
      Fail(accessor.pos,
           StrCat("<accessor count=\"", accessor.count, "\" offset=\"", accessor.offset,
                  "\" stride=\"", accessor.stride, "\"> reads ", needed, " values of '",
                  OneLine(accessor.source.substr(0, 60)), "', which holds ", it->second));
    }
  }

  std::string text_;
  std::string where_;
  std::vector<Element> stack_;
  std::vector<Group> groups_;
  std::vector<Accessor> accessors_;
  std::map<std::string, uint64_t, std::less<>> arrays_;
  std::map<std::string, std::string, std::less<>> geometry_positions_;  // Geometry -> source.
  std::map<std::string, uint64_t, std::less<>> source_counts_;          // Source -> accessor count.
  uint64_t pending_array_count_ = 0;
  std::string pending_array_id_;
};

bool ContainsColladaRoot(std::string_view text) {
  // assimp's Collada reader looks for a <COLLADA> element; its format sniffing for files of other
  // extensions looks for "<collada" in any case among the first bytes, NUL bytes removed.
  std::string head(text.substr(0, 4096));
  head.erase(std::remove(head.begin(), head.end(), '\0'), head.end());
  std::transform(head.begin(), head.end(), head.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return head.find("<collada") != std::string::npos;
}

}  // namespace

void CheckCollada(GuardedFile& file, const std::string& where) {
  const std::string& extension = file.extension();
  const bool zip = file.Head().substr(0, 4) == "PK\3\4";
  if (extension != ".dae" && extension != ".zae" && !zip && !ContainsColladaRoot(file.Head()))
    return;
  const std::string_view bytes = file.All();
  if (bytes.empty()) return;
  if (extension == ".zae" || zip) {
    const bool read =
        ForEachZipEntry(bytes, where, [&](const std::string& name, const std::string& document) {
          if (document.find("<COLLADA") == std::string::npos) return;
          ColladaCheck(document, StrCat(where, ":", OneLine(name.substr(0, 60)))).Run();
        });
    if (read) return;
    if (extension != ".zae" && !ContainsColladaRoot(bytes)) return;
  }
  ColladaCheck(std::string(bytes), where).Run();
}

}  // namespace posebench::core::internal
