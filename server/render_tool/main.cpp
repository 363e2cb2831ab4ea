// svr-render: renders one frame of a dataset to a PNG or JPEG and prints the frame's statistics
// as JSON.
//
//   svr-render DATASET_DIR [--view VIEW.json] [--view-preset NAME] -o OUT.png|OUT.jpg
//              [--quality Q] [--method split|nearest|linear] [--blend composite|maximum]
//              [--tolerance T] [--size WxH] [--backend cpu|cuda] [--threads N]
//              [--linear-jitter on|off] [--preintegration on|off] [--split-edge W]
//
// The output's extension picks the format (.png, or .jpg / .jpeg at --quality, 90 unless
// given); any other is refused before anything is rendered.
// Without --view the default view (the anterior view, superior up) frames the whole volume with
// a preset suited to its kind; --view-preset names another patient view (patient_view.h).
// Options given on the command line override the view file. The picture is the patient as the
// viewers show them: a left-handed scanner frame is written flipped left-right.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/tool_main.h"
#include "core/args.h"
#include "core/error.h"
#include "image/image.h"
#include "render/patient_view.h"
#include "render/renderer.h"
#include "render/view_json.h"
#include "store/brick_store.h"

namespace {

const char* kUsage =
    "usage: svr-render DATASET_DIR [--view VIEW.json] [--view-preset NAME] -o OUT.png|OUT.jpg\n"
    "                  [--quality Q] [--method split|nearest|linear] [--blend composite|maximum]\n"
    "                  [--tolerance T] [--size WxH] [--backend cpu|cuda] [--threads N]\n"
    "                  [--linear-jitter on|off] [--preintegration on|off] [--split-edge W]\n"
    "  -o:            .png, or .jpg / .jpeg at --quality 1..100 (default 90)\n"
    "  --view-preset: anterior (the default), posterior, left, right, superior, inferior;\n"
    "                 the camera of --view wins over it\n"
    "  --split-edge:  split planes drawn as bands W level-0 voxels wide, 0..4 (default 2;\n"
    "                 0 a sharp step; label volumes always get the step)\n";

enum class OutputFormat { Png, Jpeg };

OutputFormat outputFormat(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".png") return OutputFormat::Png;
    if (ext == ".jpg" || ext == ".jpeg") return OutputFormat::Jpeg;
    throw svr::Error("-o '" + path + "': name a .png, .jpg or .jpeg file (the extension picks the format)");
}

std::string readFile(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw svr::fileError(path, "cannot open: " + svr::errnoText());
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

int run(int argc, char** argv) {
    svr::Args args(argc, argv, {"help"});
    if (args.flag("help")) {
        std::cout << kUsage;
        return 0;
    }
    args.allowOnly({"help", "view", "view-preset", "o", "output", "quality", "method", "blend",
                    "tolerance", "size", "backend", "threads", "linear-jitter", "preintegration",
                    "split-edge"});
    if (args.positionals().size() != 1) throw svr::Error(std::string("expected one DATASET_DIR\n") + kUsage);
    std::string output = args.has("o") ? args.required("o") : args.required("output");
    const OutputFormat format = outputFormat(output);
    const std::int64_t quality = args.integer("quality", 90);
    if (args.has("quality") && format != OutputFormat::Jpeg)
        throw svr::Error("--quality is for JPEG output (-o OUT.jpg)");
    if (quality < 1 || quality > 100) throw svr::Error("--quality must be 1..100");
    svr::RenderOptions options;
    options.linearJitter = args.onOff("linear-jitter", options.linearJitter);
    if (args.has("split-edge")) {
        const double w = args.number("split-edge", options.splitEdgeWidth);
        if (!(w >= 0.0 && w <= svr::kMaxSplitEdgeWidth))
            throw svr::Error("--split-edge must be 0.." + std::to_string(int(svr::kMaxSplitEdgeWidth)) +
                             " level-0 voxels");
        options.splitEdgeWidth = float(w);
    }

    auto store = svr::BrickStore::open(args.positionals()[0]);
    const svr::VolumeInfo& volume = store->volume();
    svr::View view = svr::defaultView(volume);
    if (auto preset = args.optionalStr("view-preset"))
        view = svr::patientView(volume, svr::parsePatientView(*preset));
    if (auto path = args.optionalStr("view")) view = svr::parseViewText(readFile(*path), view, *path);
    if (auto m = args.optionalStr("method")) view.method = svr::parseMethod(m->c_str());
    if (auto b = args.optionalStr("blend")) {
        try {
            view.blend = svr::parseBlendMode(*b);
        } catch (const svr::Error& e) {
            throw svr::Error(std::string("--blend: ") + e.what());
        }
    }
    if (args.has("tolerance")) view.tolerance = float(args.number("tolerance", 8.0));
    view.preintegration = args.onOff("preintegration", view.preintegration);
    if (auto size = args.optionalStr("size")) {
        auto wh = svr::parseIntList(*size, 2, "--size");
        if (wh[0] < 1 || wh[1] < 1 || wh[0] > svr::kMaxImageSide || wh[1] > svr::kMaxImageSide)
            throw svr::Error("--size must be between 1x1 and 4096x4096");
        view.width = int(wh[0]);
        view.height = int(wh[1]);
    }
    svr::validate(view, "command line");
    std::int64_t threads = args.integer("threads", 0);
    if (threads < 0 || threads > 1024) throw svr::Error("--threads must be 0..1024");
    auto renderer = svr::makeRenderer(args.str("backend", "cpu"), unsigned(threads));
    svr::RenderResult result = renderer->render(*store, view, options);
    if (svr::isMirrored(volume)) svr::flipLeftRight(result.image.rgba.data(), result.image.width, result.image.height);
    const svr::RenderImage& image = result.image;
    if (format == OutputFormat::Png)
        svr::writePng(output, image.rgba.data(), image.width, image.height);
    else
        svr::writeFileAtomically(output, svr::encodeJpeg(image.rgba.data(), image.width, image.height, int(quality)));
    std::cout << svr::statsToJson(result.stats) << "\n";
    return 0;
}

} // namespace

int main(int argc, char** argv) { return svr::runTool("svr-render", argc, argv, run); }
