#include "render/view_json.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "render/json_checks.h"
#include "render/presets.h"

namespace svr {

using nlohmann::json;

namespace {

using namespace json_checks;

void parseCamera(const json& j, const std::string& what, CameraParams& c) {
    onlyKeys(j, what, "camera", {"position", "focalPoint", "viewUp", "viewAngle",
                                 "parallelProjection", "parallelScale"});
    if (j.contains("position")) c.position = vec3(j["position"], what, "camera.position");
    if (j.contains("focalPoint")) c.focalPoint = vec3(j["focalPoint"], what, "camera.focalPoint");
    if (j.contains("viewUp")) c.viewUp = vec3(j["viewUp"], what, "camera.viewUp");
    if (j.contains("viewAngle")) c.viewAngle = float(number(j["viewAngle"], what, "camera.viewAngle"));
    if (j.contains("parallelProjection"))
        c.parallelProjection = boolean(j["parallelProjection"], what, "camera.parallelProjection");
    if (j.contains("parallelScale"))
        c.parallelScale = float(number(j["parallelScale"], what, "camera.parallelScale"));
}

float unit(const json& j, const std::string& what, const std::string& key) {
    return number(j, what, key, 0.0, 1.0);
}

std::vector<LabelColor> parseLabels(const json& j, const std::string& what) {
    std::vector<LabelColor> out;
    for (const json& l : array(j, what, "labels", kMaxLabelColors)) {
        onlyKeys(l, what, "a labels entry", {"value", "rgba", "name"});
        if (!l.contains("value") || !l.contains("rgba"))
            fail(what, "each labels entry needs value and rgba");
        LabelColor c;
        c.value = std::uint32_t(integer(l["value"], what, "labels.value", 0, 65535));
        const json& rgba = l["rgba"];
        if (!rgba.is_array() || rgba.size() != 4) fail(what, "labels.rgba must be 4 numbers in [0, 1]");
        c.r = unit(rgba[0], what, "labels.rgba");
        c.g = unit(rgba[1], what, "labels.rgba");
        c.b = unit(rgba[2], what, "labels.rgba");
        c.a = unit(rgba[3], what, "labels.rgba");
        out.push_back(c);
    }
    return out;
}

constexpr double kMaxX = 1e9; // real values beyond this are certainly a mistake

void parsePointsForm(const json& j, const std::string& what, TransferFunctionSpec& s) {
    for (const json& p : array(j["points"], what, "transferFunction.points", kMaxTfPoints)) {
        if (!p.is_array() || p.size() != 5)
            fail(what, "transferFunction.points entries must be [value, r, g, b, a]");
        double x = number(p[0], what, "transferFunction.points value", -kMaxX, kMaxX);
        s.colors.push_back(ColorPoint{x, unit(p[1], what, "transferFunction.points r"),
                                      unit(p[2], what, "transferFunction.points g"),
                                      unit(p[3], what, "transferFunction.points b")});
        s.opacities.push_back(OpacityPoint{x, unit(p[4], what, "transferFunction.points a")});
    }
}

void parseSeparateForm(const json& j, const std::string& what, TransferFunctionSpec& s) {
    if (j.contains("colors"))
        for (const json& p : array(j["colors"], what, "transferFunction.colors", kMaxTfPoints)) {
            if (!p.is_array() || p.size() != 4)
                fail(what, "transferFunction.colors entries must be [value, r, g, b]");
            s.colors.push_back(ColorPoint{number(p[0], what, "transferFunction.colors value", -kMaxX, kMaxX),
                                          unit(p[1], what, "transferFunction.colors r"),
                                          unit(p[2], what, "transferFunction.colors g"),
                                          unit(p[3], what, "transferFunction.colors b")});
        }
    if (j.contains("opacities"))
        for (const json& p : array(j["opacities"], what, "transferFunction.opacities", kMaxTfPoints)) {
            if (!p.is_array() || p.size() != 2)
                fail(what, "transferFunction.opacities entries must be [value, a]");
            s.opacities.push_back(
                OpacityPoint{number(p[0], what, "transferFunction.opacities value", -kMaxX, kMaxX),
                             unit(p[1], what, "transferFunction.opacities a")});
        }
}

// ParaView: RGBPoints is flat [x, r, g, b, ...]; the opacity function's Points is flat
// [x, opacity, midpoint, sharpness, ...] (midpoint and sharpness are ignored: linear ramps).
void parseParaView(const json& j, const std::string& what, TransferFunctionSpec& s) {
    const json& rgb = array(j["RGBPoints"], what, "RGBPoints", 4 * kMaxTfPoints);
    if (rgb.size() % 4 != 0 || rgb.empty()) fail(what, "RGBPoints must hold groups of x, r, g, b");
    for (std::size_t i = 0; i < rgb.size(); i += 4)
        s.colors.push_back(ColorPoint{number(rgb[i], what, "RGBPoints x", -kMaxX, kMaxX),
                                      unit(rgb[i + 1], what, "RGBPoints r"),
                                      unit(rgb[i + 2], what, "RGBPoints g"),
                                      unit(rgb[i + 3], what, "RGBPoints b")});
    if (j.contains("Points")) {
        const json& pts = array(j["Points"], what, "Points", 4 * kMaxTfPoints);
        if (pts.size() % 4 != 0 || pts.empty())
            fail(what, "Points must hold groups of x, opacity, midpoint, sharpness");
        for (std::size_t i = 0; i < pts.size(); i += 4)
            s.opacities.push_back(OpacityPoint{number(pts[i], what, "Points x", -kMaxX, kMaxX),
                                               unit(pts[i + 1], what, "Points opacity")});
    }
}

} // namespace

TransferFunctionSpec parseTransferFunction(const json& jIn, const std::string& what) {
    try {
        const json* j = &jIn;
        if (j->is_string()) return presetTransferFunction(j->get<std::string>());
        if (j->is_array()) { // a ParaView colour-map file: a list of maps, the first is used
            if (j->empty() || !(*j)[0].is_object())
                fail(what, "a transferFunction array must hold a ParaView colour map object");
            j = &(*j)[0];
        }
        if (!j->is_object()) fail(what, "transferFunction must be a preset name or an object");
        TransferFunctionSpec s;
        if (j->contains("preset")) {
            onlyKeys(*j, what, "transferFunction", {"preset"});
            if (!(*j)["preset"].is_string()) fail(what, "transferFunction.preset must be a string");
            return presetTransferFunction((*j)["preset"].get<std::string>());
        }
        if (j->contains("RGBPoints")) {
            parseParaView(*j, what, s); // ParaView maps carry many other keys: ignored
        } else {
            onlyKeys(*j, what, "transferFunction",
                     {"points", "colors", "opacities", "relative", "labels", "labelOpacity",
                      "name", "description"});
            if (j->contains("points")) {
                if (j->contains("colors") || j->contains("opacities"))
                    fail(what, "transferFunction: give points or colors/opacities, not both");
                parsePointsForm(*j, what, s);
            } else {
                parseSeparateForm(*j, what, s);
            }
        }
        if (j->contains("relative")) s.relative = boolean((*j)["relative"], what, "transferFunction.relative");
        if (j->contains("labels")) s.labels = parseLabels((*j)["labels"], what);
        if (j->contains("labelOpacity"))
            s.labelOpacity = unit((*j)["labelOpacity"], what, "transferFunction.labelOpacity");
        return s;
    } catch (const json::exception& e) {
        throw fileError(what, std::string("bad transfer function: ") + e.what());
    }
}

View parseView(const json& j, const View& defaults, const std::string& what,
               const std::set<std::string>& extraKeys) {
    try {
        std::set<std::string> known = {"camera", "clip", "transferFunction", "labels", "method",
                                       "blendMode", "preintegration", "tolerance", "size", "background",
                                       "lighting"};
        known.insert(extraKeys.begin(), extraKeys.end());
        onlyKeys(j, what, "the view", known);
        View v = defaults;
        if (j.contains("camera")) parseCamera(j["camera"], what, v.camera);
        if (j.contains("clip")) {
            const json& c = j["clip"];
            if (c.is_null()) {
                v.clip = false;
            } else {
                onlyKeys(c, what, "clip", {"min", "max"});
                if (!c.contains("min") || !c.contains("max")) fail(what, "clip needs min and max");
                v.clip = true;
                v.clipBox = Box{vec3(c["min"], what, "clip.min"), vec3(c["max"], what, "clip.max")};
            }
        }
        if (j.contains("transferFunction"))
            v.transferFunction = parseTransferFunction(j["transferFunction"], what);
        if (j.contains("labels")) v.transferFunction.labels = parseLabels(j["labels"], what);
        if (j.contains("method")) {
            if (!j["method"].is_string()) fail(what, "method must be split, nearest or linear");
            try {
                v.method = parseMethod(j["method"].get<std::string>().c_str());
            } catch (const Error& e) {
                fail(what, e.what());
            }
        }
        if (j.contains("blendMode")) {
            const json& b = j["blendMode"];
            if (!b.is_string()) fail(what, "blendMode must be composite or maximum");
            try {
                v.blend = parseBlendMode(b.get<std::string>());
            } catch (const Error& e) {
                fail(what, e.what());
            }
        }
        if (j.contains("preintegration")) {
            if (!j["preintegration"].is_boolean()) fail(what, "preintegration must be true or false");
            v.preintegration = j["preintegration"].get<bool>();
        }
        if (j.contains("tolerance")) v.tolerance = number(j["tolerance"], what, "tolerance", 0.0, 1e6);
        if (j.contains("size")) {
            const json& s = j["size"];
            if (!s.is_array() || s.size() != 2) fail(what, "size must be [width, height]");
            v.width = int(integer(s[0], what, "size width", 1, kMaxImageSide));
            v.height = int(integer(s[1], what, "size height", 1, kMaxImageSide));
        }
        if (j.contains("background")) {
            const json& b = j["background"];
            if (!b.is_array() || (b.size() != 3 && b.size() != 4))
                fail(what, "background must be [r, g, b] or [r, g, b, a] in [0, 1]");
            v.background = Rgba{unit(b[0], what, "background"), unit(b[1], what, "background"),
                                unit(b[2], what, "background"),
                                b.size() == 4 ? unit(b[3], what, "background") : 1.f};
        }
        if (j.contains("lighting")) {
            const json& l = j["lighting"];
            onlyKeys(l, what, "lighting", {"ambient", "diffuse", "specular", "shininess"});
            if (l.contains("ambient")) v.lighting.ambient = number(l["ambient"], what, "lighting.ambient", 0, 10);
            if (l.contains("diffuse")) v.lighting.diffuse = number(l["diffuse"], what, "lighting.diffuse", 0, 10);
            if (l.contains("specular")) v.lighting.specular = number(l["specular"], what, "lighting.specular", 0, 10);
            if (l.contains("shininess"))
                v.lighting.shininess = number(l["shininess"], what, "lighting.shininess", 0, 10000);
        }
        validate(v, what.c_str());
        return v;
    } catch (const json::exception& e) {
        throw fileError(what, std::string("bad view: ") + e.what());
    }
}

View parseViewText(const std::string& text, const View& defaults, const std::string& what,
                   const std::set<std::string>& extraKeys) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        throw fileError(what, std::string("not valid JSON: ") + e.what());
    }
    return parseView(j, defaults, what, extraKeys);
}

json transferFunctionToJson(const TransferFunctionSpec& s) {
    if (!s.preset.empty()) return json{{"preset", s.preset}};
    json j;
    json colors = json::array(), opacities = json::array(), labels = json::array();
    for (const ColorPoint& c : s.colors) colors.push_back({c.x, c.r, c.g, c.b});
    for (const OpacityPoint& o : s.opacities) opacities.push_back({o.x, o.a});
    for (const LabelColor& l : s.labels)
        labels.push_back({{"value", l.value}, {"rgba", {l.r, l.g, l.b, l.a}}});
    j["colors"] = colors;
    j["opacities"] = opacities;
    j["relative"] = s.relative;
    j["labels"] = labels;
    j["labelOpacity"] = s.labelOpacity;
    return j;
}

json viewToJson(const View& v) {
    const CameraParams& c = v.camera;
    json j;
    j["camera"] = {{"position", {c.position.x, c.position.y, c.position.z}},
                   {"focalPoint", {c.focalPoint.x, c.focalPoint.y, c.focalPoint.z}},
                   {"viewUp", {c.viewUp.x, c.viewUp.y, c.viewUp.z}},
                   {"viewAngle", c.viewAngle},
                   {"parallelProjection", c.parallelProjection},
                   {"parallelScale", c.parallelScale}};
    if (v.clip)
        j["clip"] = {{"min", {v.clipBox.lo.x, v.clipBox.lo.y, v.clipBox.lo.z}},
                     {"max", {v.clipBox.hi.x, v.clipBox.hi.y, v.clipBox.hi.z}}};
    else
        j["clip"] = nullptr;
    j["transferFunction"] = transferFunctionToJson(v.transferFunction);
    j["method"] = toString(v.method);
    j["blendMode"] = toString(v.blend);
    j["preintegration"] = v.preintegration;
    j["tolerance"] = v.tolerance;
    j["size"] = {v.width, v.height};
    j["background"] = {v.background.r, v.background.g, v.background.b, v.background.a};
    j["lighting"] = {{"ambient", v.lighting.ambient},
                     {"diffuse", v.lighting.diffuse},
                     {"specular", v.lighting.specular},
                     {"shininess", v.lighting.shininess}};
    return j;
}

} // namespace svr
