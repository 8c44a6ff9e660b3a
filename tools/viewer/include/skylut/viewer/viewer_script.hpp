// Scripted input for headless runs of `skylut view` (--script FILE; docs/viewer.md "Scripts"):
// timed parameter changes, key presses and actions, so a test or the docs' screenshot script
// can drive the app exactly as a user would, frame by frame, without a human at the keyboard.
//
// Format (JSON):
//   {"events": [
//     {"frame": 5,  "set": "rayleigh.scale_height_m", "value": 6000},
//     {"frame": 6,  "action": "wait_bake"},
//     {"frame": 10, "key": "W", "hold": 30},
//     {"frame": 40, "action": "screenshot", "path": "after.png"},
//     {"frame": 41, "key": "F12"}
//   ]}
// Every event has "frame" (an integer >= 0: the frame before whose drawing it applies) and
// exactly one of "set" (+ "value"), "key" (+ optional "hold", frames held, default 1) or
// "action" (+ "path" where the action writes a file). Events of one frame apply in file order.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace skylut::viewer {

enum class EventKind { set, key, action };

struct ScriptEvent {
  int frame = 0;
  EventKind kind = EventKind::set;
  std::string name;      // set: parameter id; key: key name; action: action name
  double value = 0.0;    // set
  int hold_frames = 1;   // key
  std::string path;      // action: screenshot / save_atmosphere / bake_directory
};

struct Script {
  std::vector<ScriptEvent> events;  // sorted by frame, file order within a frame
  // The events that apply before frame `frame` is drawn.
  std::vector<const ScriptEvent*> events_at(int frame) const;
  int last_frame() const;  // -1 when empty
};

// Key names a script may press: what the window's keys do (docs/viewer.md "Controls").
const std::vector<std::string>& script_key_names();
// Actions: ground, space, screenshot, save_atmosphere, bake_directory, wait_bake, quit,
// toggle_ui, defaults:<group> (a group of viewer_params.hpp), profile:<name> (a built-in scene
// profile of scene_profile_names(): switches the profile of the bakes and re-bakes).
bool is_script_action(std::string_view action);
bool action_needs_path(std::string_view action);

// Parses and validates a script: every error names `source`, the event index and the field
// (e.g. "run.json: events[2].set = \"rayleigh.foo\" is not a parameter; known: ..."). "set"
// names are checked against the atmosphere and view parameters (viewer_params.hpp); values
// are checked when applied (an atmosphere edit goes through validate_atmosphere). Throws
// ViewerInputError.
Script parse_script(std::string_view json_text, std::string_view source);
Script load_script(const std::filesystem::path& path);

}  // namespace skylut::viewer
