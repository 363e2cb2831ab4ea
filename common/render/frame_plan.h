// The host-side preparation of one frame that every backend shares: validation, the transfer
// function table, the camera, the cut parameters, and the RenderFrame fields that do not
// depend on where the bricks live. Backends add the cut (with their own notion of which
// bricks are available), the brick tables and the output buffers.
#pragma once

#include "render/cut.h"
#include "render/ray_caster.h"
#include "render/renderer.h"

namespace svr {

struct FramePlan {
    Camera camera;
    TransferFunction tf;
    CutParams cutParams;
    Vec3 spacing{1.f, 1.f, 1.f};
    Vec3 invSpacing{1.f, 1.f, 1.f};
    bool hasData = false; // the dataset has a root brick for the view's method
    float linearStep = 0.5f; // data voxels between linear samples (options.linearStepScale / 2)
    bool jitter = true;      // options.linearJitter
    bool preintegrate = false; // view.preintegration
    float splitEdgeWidth = 0.f; // options.splitEdgeWidth, 0 for label volumes
};

// `range` is the dataset's stored value range (storedValueRange, cached per dataset).
FramePlan planFrame(const BrickProvider& provider, const View& view, const RenderOptions& options,
                    const ValueRange& range);

// Everything in a RenderFrame but nodes, brick tables and outputs (left null).
RenderFrame frameTemplate(const FramePlan& plan, const View& view, int brickEdge, int apron);

// The cut's share of the statistics: level histogram, nodes, leaves, bricks used and missing.
void addCutStats(const Cut& cut, RenderStats& stats);

} // namespace svr
