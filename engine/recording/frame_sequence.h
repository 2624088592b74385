// A rendered trial on disk: numbered PNG frames per view, or a video. Frames
// are rendered into a folder beside the target and renamed into place at
// the end, so a failed render leaves the previous frames as they were.
#pragma once

#include <filesystem>
#include <ostream>
#include <vector>

#include "engine/recording/trial_renderer.h"

namespace evacsim::engine {

// DIR/<view>/000000.png ... one per frame, for each view. `progress` (may be
// null) gets a line every tenth of the way.
void WriteFrameSequences(TrialRenderer& renderer, const std::vector<Actors>& actors,
                         const std::vector<double>& times, const std::vector<FrameView>& views,
                         const std::filesystem::path& dir, std::ostream* progress);

// The composite of each frame, as H.264 in MP4 at `fps`.
void WriteCompositeVideo(TrialRenderer& renderer, const std::vector<Actors>& actors,
                         const std::vector<double>& times, const std::filesystem::path& file,
                         double fps, std::ostream* progress);

// The PNG frames of `dir` (by name) as H.264 in MP4. Throws
// std::runtime_error naming the folder when it has none, or frames of
// differing sizes.
void EncodeFrames(const std::filesystem::path& dir, double fps, const std::filesystem::path& file);

}  // namespace evacsim::engine
