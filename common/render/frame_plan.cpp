#include "render/frame_plan.h"

#include "core/error.h"

namespace svr {

FramePlan planFrame(const BrickProvider& provider, const View& view, const RenderOptions& options,
                    const ValueRange& range) {
    validate(view, "view");
    const VolumeInfo& volume = provider.volume();
    const LevelGeometry& geometry = provider.geometry();
    FramePlan plan;
    if (geometry.levelCount > 0)
        plan.hasData = provider.node(BrickKey{view.method, std::uint8_t(geometry.levelCount - 1), 0, 0, 0}).exists();
    plan.tf = TransferFunction(view.transferFunction, volume, range.lo, range.hi);
    plan.camera = Camera::make(view.camera, view.width, view.height);
    plan.spacing = Vec3(float(volume.spacing[0]), float(volume.spacing[1]), float(volume.spacing[2]));
    plan.invSpacing = Vec3(1.f) / plan.spacing;
    CutParams& params = plan.cutParams;
    params.method = view.method;
    params.tolerance = view.tolerance;
    params.clip = view.clip ? Box{view.clipBox.lo * plan.invSpacing, view.clipBox.hi * plan.invSpacing}
                            : Box{Vec3(-kInfinity), Vec3(kInfinity)};
    params.skipEmpty = options.skipEmpty;
    if (!(options.linearStepScale > 0.f && options.linearStepScale <= 1.f))
        throw Error("linearStepScale must be in (0, 1]");
    plan.linearStep = 0.5f * options.linearStepScale;
    plan.jitter = options.linearJitter;
    plan.preintegrate = view.preintegration;
    if (!(options.splitEdgeWidth >= 0.f && options.splitEdgeWidth <= kMaxSplitEdgeWidth))
        throw Error("splitEdgeWidth must be in [0, " + std::to_string(int(kMaxSplitEdgeWidth)) +
                    "] level-0 voxels");
    plan.splitEdgeWidth = volume.kind == VolumeKind::Scalar ? options.splitEdgeWidth : 0.f;
    return plan;
}

RenderFrame frameTemplate(const FramePlan& plan, const View& view, int brickEdge, int apron) {
    RenderFrame frame;
    frame.camera = plan.camera;
    frame.tf = plan.tf.view();
    frame.lighting = view.lighting;
    frame.method = view.method;
    frame.blend = view.blend;
    frame.brickEdge = brickEdge;
    frame.apron = apron;
    frame.invSpacing = plan.invSpacing;
    frame.minSpacing = minComponent(plan.spacing);
    frame.background = view.background;
    frame.linearStep = plan.linearStep;
    frame.jitter = plan.jitter;
    frame.preintegrate = plan.preintegrate && plan.tf.view().integral != nullptr;
    frame.splitEdgeHalf = 0.5f * plan.splitEdgeWidth;
    return frame;
}

void addCutStats(const Cut& cut, RenderStats& stats) {
    stats.levelHistogram = cut.levelHistogram;
    stats.cutNodes = std::int64_t(cut.nodes.size());
    stats.leaves = cut.leaves;
    stats.bricksUsed = std::int64_t(cut.slots.size()) + cut.uniformLeaves;
    stats.bricksMissing = cut.missing;
    stats.final = cut.missing == 0;
}

} // namespace svr
