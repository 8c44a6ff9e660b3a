// Script parsing (viewer_script.hpp). Strict: an unknown field, a misspelt parameter or key,
// a fractional frame are errors naming the event, so a test script cannot silently do less
// than it says.
#include "skylut/viewer/viewer_script.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "skylut/viewer/viewer.hpp"
#include "skylut/viewer/viewer_params.hpp"

namespace skylut::viewer {
namespace {

using nlohmann::json;

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

const std::vector<std::string>& plain_actions() {
  static const std::vector<std::string> a = {"ground", "space", "screenshot", "save_atmosphere",
                                             "bake_directory", "wait_bake", "quit", "toggle_ui",
                                             "ozone:on", "ozone:off", "multiple:approx", "multiple:orders",
                                             "multiple:none"};
  return a;
}

std::vector<std::string> all_action_names() {
  std::vector<std::string> names = plain_actions();
  for (const auto& g : parameter_groups()) names.push_back("defaults:" + g);
  for (const auto& p : scene_profile_names()) names.push_back("profile:" + p);
  return names;
}

std::vector<std::string> settable_names() {
  std::vector<std::string> names;
  for (const auto& p : atmosphere_parameters()) names.push_back(p.id);
  for (const auto& p : view_parameters()) names.push_back(p.id);
  return names;
}

}  // namespace

const std::vector<std::string>& script_key_names() {
  static const std::vector<std::string> keys = {"W", "A", "S", "D", "Q", "E", "LeftShift", "F12", "P",
                                                "G", "O", "F1", "Escape", "M", "Space"};
  return keys;
}

bool is_script_action(std::string_view action) {
  const auto names = all_action_names();
  return std::find(names.begin(), names.end(), action) != names.end();
}

bool action_needs_path(std::string_view action) {
  return action == "save_atmosphere" || action == "bake_directory";
}

std::vector<const ScriptEvent*> Script::events_at(int frame) const {
  std::vector<const ScriptEvent*> out;
  for (const auto& e : events)
    if (e.frame == frame) out.push_back(&e);
  return out;
}

int Script::last_frame() const {
  int last = -1;
  for (const auto& e : events) last = std::max(last, e.frame + (e.kind == EventKind::key ? e.hold_frames - 1 : 0));
  return last;
}

Script parse_script(std::string_view text, std::string_view source) {
  const std::string src(source);
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    throw ViewerInputError(src + ": malformed JSON: " + e.what());
  }
  auto fail = [&](const std::string& where, const std::string& what) -> void {
    throw ViewerInputError(src + ": " + where + " " + what);
  };
  if (!doc.is_object()) fail("the document", "must be an object {\"events\": [...]}");
  for (const auto& item : doc.items())
    if (item.key() != "events") fail(item.key(), "is not a known field; known: events");
  if (!doc.contains("events") || !doc["events"].is_array()) fail("events", "is missing or not an array");

  Script script;
  const json& events = doc["events"];
  for (std::size_t i = 0; i < events.size(); ++i) {
    const std::string at = "events[" + std::to_string(i) + "]";
    const json& e = events[i];
    if (!e.is_object()) fail(at, "must be an object");
    for (const auto& item : e.items()) {
      static const std::vector<std::string> known = {"frame", "set", "value", "key", "hold", "action", "path"};
      if (std::find(known.begin(), known.end(), item.key()) == known.end())
        fail(at + "." + item.key(), "is not a known field; known: " + join(known));
    }
    ScriptEvent ev;
    if (!e.contains("frame")) fail(at + ".frame", "is missing (an integer >= 0)");
    const json& f = e["frame"];
    if (!f.is_number_integer() || f.get<long long>() < 0 || f.get<long long>() > 100000000)
      fail(at + ".frame = " + f.dump(), "must be an integer, 0 <= frame <= 1e8");
    ev.frame = f.get<int>();
    const int kinds = int(e.contains("set")) + int(e.contains("key")) + int(e.contains("action"));
    if (kinds != 1) fail(at, "must have exactly one of \"set\", \"key\", \"action\"");
    auto only = [&](std::initializer_list<const char*> allowed) {
      for (const auto& item : e.items()) {
        if (item.key() == "frame") continue;
        if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return item.key() == a; }) ==
            allowed.end())
          fail(at + "." + item.key(), "does not apply to this event");
      }
    };
    if (e.contains("set")) {
      only({"set", "value"});
      if (!e["set"].is_string()) fail(at + ".set", "must be a string");
      ev.kind = EventKind::set;
      ev.name = e["set"].get<std::string>();
      if (!find_atmosphere_parameter(ev.name) && !find_view_parameter(ev.name))
        fail(at + ".set = \"" + ev.name + "\"", "is not a parameter; known: " + join(settable_names()));
      if (!e.contains("value") || !e["value"].is_number())
        fail(at + ".value", "is missing or not a number");
      ev.value = e["value"].get<double>();
      if (!std::isfinite(ev.value)) fail(at + ".value", "must be finite");
    } else if (e.contains("key")) {
      only({"key", "hold"});
      if (!e["key"].is_string()) fail(at + ".key", "must be a string");
      ev.kind = EventKind::key;
      ev.name = e["key"].get<std::string>();
      const auto& keys = script_key_names();
      if (std::find(keys.begin(), keys.end(), ev.name) == keys.end())
        fail(at + ".key = \"" + ev.name + "\"", "is not a key the viewer handles; known: " + join(keys));
      if (e.contains("hold")) {
        const json& h = e["hold"];
        if (!h.is_number_integer() || h.get<long long>() < 1 || h.get<long long>() > 1000000)
          fail(at + ".hold = " + h.dump(), "must be an integer, 1 <= hold <= 1e6 (frames)");
        ev.hold_frames = h.get<int>();
      }
    } else {
      only({"action", "path"});
      if (!e["action"].is_string()) fail(at + ".action", "must be a string");
      ev.kind = EventKind::action;
      ev.name = e["action"].get<std::string>();
      if (!is_script_action(ev.name))
        fail(at + ".action = \"" + ev.name + "\"", "is not an action; known: " + join(all_action_names()));
      if (e.contains("path")) {
        if (!e["path"].is_string() || e["path"].get<std::string>().empty())
          fail(at + ".path", "must be a non-empty string");
        ev.path = e["path"].get<std::string>();
        if (ev.name != "screenshot" && !action_needs_path(ev.name))
          fail(at + ".path", "does not apply to action \"" + ev.name + "\"");
      } else if (action_needs_path(ev.name)) {
        fail(at + ".path", "is missing; action \"" + ev.name + "\" writes to it");
      }
    }
    script.events.push_back(ev);
  }
  std::stable_sort(script.events.begin(), script.events.end(),
                   [](const ScriptEvent& a, const ScriptEvent& b) { return a.frame < b.frame; });
  return script;
}

Script load_script(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ViewerInputError(path.string() + ": cannot open the script file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_script(text.str(), path.string());
}

}  // namespace skylut::viewer
