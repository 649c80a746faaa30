// thicket's library API in one include. The headers installed under include/thicket/ are the
// public API; headers under a `detail/` folder and the command line (hybrid/cli/) are internal
// and not installed.
//
// Conventions, for every public function of hybrid/, stochastic/, meshlod/ and render/:
// - Units: positions in scene units (whatever the scene file uses), angles in degrees where a
//   scene file gives them, sizes on screen in pixels, times in seconds, memory in bytes.
// - Colours are linear RGB floats (albedo in [0, 1]); images are linear, row-major from the
//   top; sRGB appears only in 8-bit files written for people (PNG).
// - Arrays are flat and interleaved: 3 floats per position, normal or colour, 2 per texture
//   coordinate, 3 indices per triangle, 4 floats (x, y, z, radius) per curve control point.
// - Errors: bad input (a file, a scene key, a setting out of its stated range) throws
//   hybrid::InputError, whose message names the file and what is wrong; anything else that
//   fails throws a std::exception. Every range and throw is stated at each entry point.
// - Threading: functions take no locks and share nothing between calls except what a
//   parameter says; one PreparedObject is used by one thread at a time (its progressive-mesh
//   cache is filled on first use, and its element file is verified chunk by chunk as it is
//   read), while different PreparedObjects may be simplified in parallel. Rendering uses all
//   cores unless RenderSettings::threads says otherwise (0 = all).
// - Determinism: the same inputs, seeds and settings give bit-identical outputs on any thread
//   count.
#pragma once

#include "hybrid/assets/classify.h"             // classify(): element detail or aggregate
#include "hybrid/frame/frame_plan.h"            // plan_frame(): what a frame needs of each object
#include "hybrid/frame/pipeline.h"              // render_frame(): plan, simplify, render
#include "hybrid/frame/prepared_object.h"       // prepare_object(), prepare_scene(): import once
#include "hybrid/frame/scene.h"                 // SceneDescription, load_scene()
#include "hybrid/frame/simplify_object.h"       // simplify_object(): one object for one camera
#include "hybrid/input_error.h"                 // InputError
#include "hybrid/io/mesh_export.h"              // write_parts(): PLY, OBJ, OFF
#include "hybrid/io/mesh_import.h"              // load_mesh()
