#include "loadtest/make_path.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "client/core/camera_path.h"
#include "core/args.h"
#include "loadtest/http_mode.h"
#include "loadtest/options.h"
#include "render/renderer.h"
#include "render/view_json.h"

namespace svr::loadtest {

using nlohmann::json;

namespace {

const char* kUsage = R"(svr-loadtest make-path: writes a camera path of bursts and still periods.

  svr-loadtest make-path -o PATH.json [--kind orbit|zoom-pan]
      (--dims WxHxD [--spacing X,Y,Z] | --description DATASET.json | --url ws://HOST:PORT --dataset NAME [--token T])
      [--bursts 4] [--steps 60] [--step-ms 16] [--still-ms 1200] [--degrees 45] [--zoom 0.5] [--pan 0.25]

orbit: each burst turns the camera --degrees about the volume centre's vertical axis in --steps
steps --step-ms apart, then "end" and --still-ms without input. zoom-pan: bursts that zoom in
to --zoom of the distance, pan right by --pan of the diagonal, zoom out, pan back. The start is
the dataset's default view: from its description, or computed from --dims and --spacing as the
server computes it.
)";

// Four decimals are far below a voxel and keep the files small.
json rounded(const json& j) {
    if (j.is_number_float()) return std::round(j.get<double>() * 1e4) / 1e4;
    if (j.is_array() || j.is_object()) {
        json out = j;
        for (auto& v : out)
            v = rounded(v);
        return out;
    }
    return j;
}

client::DatasetFrame frameFromGrid(const Args& args) {
    VolumeInfo v;
    const auto dims = parseIntList(args.required("dims"), 3, "--dims");
    for (int a = 0; a < 3; ++a)
        v.dims[std::size_t(a)] = dims[std::size_t(a)];
    if (args.has("spacing")) {
        const auto s = parseNumberList(args.required("spacing"), 3, "--spacing");
        for (int a = 0; a < 3; ++a)
            v.spacing[std::size_t(a)] = s[std::size_t(a)];
    }
    validate(v, "--dims/--spacing");
    client::DatasetFrame frame;
    for (int a = 0; a < 3; ++a)
        frame.extent[std::size_t(a)] = double(v.dims[std::size_t(a)]) * v.spacing[std::size_t(a)];
    frame.camera = viewToJson(defaultView(v))["camera"];
    return frame;
}

client::DatasetFrame frameFromArgs(const Args& args) {
    const int sources = int(args.has("dims")) + int(args.has("description")) + int(args.has("url"));
    if (sources != 1)
        throw UsageError("give one of --dims, --description or --url (see make-path --help)");
    if (args.has("dims")) return frameFromGrid(args);
    if (args.has("description")) {
        const std::string file = args.required("description");
        std::ifstream f(file, std::ios::binary);
        if (!f) throw fileError(file, "cannot open: " + errnoText());
        const json j = json::parse(f, nullptr, false);
        if (j.is_discarded())
            throw fileError(file, "not valid JSON (save GET /api/v1/datasets/NAME)");
        return client::datasetFrameFromDescription(j, file);
    }
    Options o;
    o.target = parseTarget(args.required("url"));
    if (!o.target.loopback && !args.flag("allow-remote"))
        throw UsageError("'" + o.target.host + "' is not a loopback address: give --allow-remote");
    o.dataset = args.required("dataset");
    o.token = args.str("token", "");
    return client::datasetFrameFromDescription(fetchDescription(o), o.dataset);
}

} // namespace

int makePathCommand(int argc, char** argv) {
    Args args(argc, argv, {"help", "allow-remote"});
    if (args.flag("help")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    std::string out, kind;
    client::OrbitOptions orbit;
    client::ZoomPanOptions zoomPan;
    client::DatasetFrame frame;
    const auto usage = [](const std::exception& e) {
        std::fprintf(stderr, "svr-loadtest make-path: %s\n", e.what());
        return 2;
    };
    try {
        args.allowOnly({"help", "allow-remote", "o", "out", "kind", "dims", "spacing",
                        "description", "url", "dataset", "token", "bursts", "steps", "step-ms",
                        "still-ms", "degrees", "zoom", "pan"});
        if (!args.positionals().empty())
            throw UsageError("make-path takes no positional arguments (see --help)");
        out = args.has("out") ? args.required("out") : args.required("o");
        kind = args.str("kind", "orbit");
        if (kind != "orbit" && kind != "zoom-pan")
            throw UsageError("--kind must be orbit or zoom-pan");
        orbit.bursts = zoomPan.bursts = int(args.integer("bursts", orbit.bursts));
        orbit.stepsPerBurst = zoomPan.stepsPerBurst =
            int(args.integer("steps", orbit.stepsPerBurst));
        orbit.stepMs = zoomPan.stepMs = args.number("step-ms", orbit.stepMs);
        orbit.stillMs = zoomPan.stillMs = args.number("still-ms", orbit.stillMs);
        orbit.degreesPerBurst = args.number("degrees", orbit.degreesPerBurst);
        zoomPan.zoomFactor = args.number("zoom", zoomPan.zoomFactor);
        zoomPan.panFraction = args.number("pan", zoomPan.panFraction);
        if (args.has("dims")) frame = frameFromArgs(args); // from the command line alone
    } catch (const std::exception& e) {
        return usage(e);
    }
    try {
        if (!args.has("dims"))
            frame = frameFromArgs(args); // a file or a server: their errors exit 1
    } catch (const UsageError& e) {
        return usage(e);
    }
    client::CameraPath path;
    try {
        path =
            kind == "orbit" ? client::orbitPath(frame, orbit) : client::zoomPanPath(frame, zoomPan);
    } catch (const Error& e) {
        return usage(e);
    }
    // One step a line; checked by the parser the load test uses before it is written.
    const json steps = rounded(client::cameraPathToJson(path));
    client::parseCameraPath(steps, out);
    std::string text = "[\n";
    for (std::size_t i = 0; i < steps.size(); ++i)
        text += "  " + steps[i].dump() + (i + 1 < steps.size() ? ",\n" : "\n");
    text += "]\n";
    const std::string tmp = out + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        f << text;
        if (!f) throw fileError(out, "cannot write: " + errnoText());
    }
    if (std::rename(tmp.c_str(), out.c_str()) != 0)
        throw fileError(out, "cannot write: " + errnoText());
    std::printf("wrote %s: %zu steps, %zu views, %.1f s\n", out.c_str(), path.steps.size(),
                path.viewCount(), path.durationMs() / 1000);
    return 0;
}

} // namespace svr::loadtest
