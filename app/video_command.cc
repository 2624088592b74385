// evacsim video: a folder of numbered PNG frames as an H.264 MP4.
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "engine/recording/frame_sequence.h"

namespace evacsim::app {
namespace {

struct VideoCommandOptions {
  std::string dir;
  double fps = 20.0;
  std::string out;
};

}  // namespace

void AddVideoCommand(CLI::App& app) {
  auto o = std::make_shared<VideoCommandOptions>();
  CLI::App* cmd = app.add_subcommand("video", "A folder of PNG frames (by name) as an H.264 MP4");
  cmd->add_option("dir", o->dir, "Folder of frames, e.g. FRAMES/composite")->required();
  cmd->add_option("--fps", o->fps, "Frames per second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 240.0));
  cmd->add_option("--out", o->out, "MP4 file")->required();
  cmd->callback([o] {
    engine::EncodeFrames(o->dir, o->fps, o->out);
    std::printf("wrote %s\n", o->out.c_str());
  });
}

}  // namespace evacsim::app
