// Where `pivol render` writes its EXR and PNG preview: from the scene's film.output and
// film.png and the command line's -o, --png and --no-png. Resolved and prepared (folders
// created) before anything is rendered, so a bad path fails at once, not after the render.
#pragma once
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace pivol {

struct OutputRequest {
    std::string output;   // -o: an .exr, or a .png with its EXR beside it; empty: film.output
    std::string png;      // --png; empty: the preview -o or the scene implies
    bool no_png = false;  // --no-png
};

struct RenderOutputs {
    std::string exr;
    std::string png;                         // empty: no preview
    std::vector<std::string> snapshots;      // --snapshots: OUT_<t>s.exr
    std::string partial;                     // written if the render is interrupted: OUT.partial.exr
    std::string denoised_exr, denoised_png;  // film.denoise: OUT.denoised.exr (and .png beside the preview)
};

// -o moves the scene's preview beside the EXR (same stem) unless --png names one; an output
// ending in .png means that preview, with the EXR beside it. Throws InputError naming
// /film/output for an extension other than .exr or .png, and /film/png for a preview not
// ending in .png.
RenderOutputs resolve_render_outputs(const Scene& scene, const OutputRequest& request,
                                     const std::vector<double>& snapshot_seconds);

// Throws InputError naming /film/output or /film/png where an output is a file the render reads
// (the scene, its meshes, grids and maps, `resume`) or another of its outputs; the EXR
// and the partial image may replace the image resumed, whose samples they hold. Then creates the
// missing folders; throws where one cannot be created or written.
void prepare_render_outputs(const Scene& scene, const RenderOutputs& outputs, const std::string& resume);

}  // namespace pivol
