// AutomataLayer: the VTK pipeline of the discs and their annotations (see the header).
//
// Pipeline: vtkPolyData (float points, point scalars "field" in display units, point array
// "radius" in m) -> vtkPointGaussianMapper (disc splat shader, scale array "radius" so a splat's
// half-width is the automaton's radius in world units, not emissive, unlit) -> vtkActor. The
// lookup table maps display-unit values, so the scalar bar reads in the unit of its title.
#include "AutomataLayer.hpp"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkColorTransferFunction.h>
#include <vtkCoordinate.h>
#include <vtkFloatArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkVariant.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace mca::ui {

namespace {

// A flat disc with a thin dark rim (so touching automata stay distinguishable); the centre keeps
// the lookup table's colour exactly. offsetVCVSOutput runs over [-1, 1] across the splat.
constexpr const char* kDiscShader =
    "//VTK::Color::Impl\n"
    "float dist2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "if (dist2 > 1.0) { discard; }\n"
    "if (dist2 > 0.72) { diffuseColor *= 0.45; ambientColor *= 0.45; }\n";

// Categorical fields (body, material): a palette of distinct colours, one per index.
constexpr double kPalette[][3] = {
    {0.894, 0.467, 0.165}, {0.259, 0.522, 0.780}, {0.349, 0.694, 0.314}, {0.839, 0.153, 0.157},
    {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
    {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}};
constexpr int kPaletteSize = 10;

constexpr float kOverlayZ = 0.01f; // m toward the camera (at z = 1): drawn over the discs

// 1, 2 or 5 times a power of ten, at most x.
double niceBelow(double x) {
    if (!(x > 0.0)) return 0.0;
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * p <= x) return m * p;
    return p;
}

// The bar's title in short lines (words joined up to 10 characters, the unit on its own line):
// VTK centres the title over the bar, and one long line runs off a narrow picture.
QString wrappedTitle(const QString& title) {
    const auto open = title.lastIndexOf(" (");
    const QString words = open < 0 ? title : title.left(open);
    QStringList lines;
    for (const QString& w : words.split(' ', Qt::SkipEmptyParts)) {
        if (!lines.isEmpty() && lines.back().size() + 1 + w.size() <= 10)
            lines.back() += " " + w;
        else
            lines << w;
    }
    if (open >= 0) lines << title.mid(open + 1);
    return lines.join('\n');
}

} // namespace

DisplayUnit displayUnitFor(Field f, double maxAbs) {
    const QString unit = fieldInfo(f).unit;
    if (unit == "Pa") {
        if (maxAbs >= 1e9) return {1e-9, "GPa"};
        if (maxAbs >= 1e6) return {1e-6, "MPa"};
        if (maxAbs >= 1e3) return {1e-3, "kPa"};
        return {1.0, "Pa"};
    }
    return {1.0, unit};
}

QString formatTime(double s) {
    const double a = std::abs(s);
    if (a == 0.0) return "0 s";
    if (a < 1e-6) return QString::number(s * 1e9, 'g', 4) + " ns";
    if (a < 1e-3) return QString::number(s * 1e6, 'g', 4) + " \u00b5s";
    if (a < 1.0) return QString::number(s * 1e3, 'g', 4) + " ms";
    return QString::number(s, 'g', 4) + " s";
}

QString formatLength(double m) {
    const double a = std::abs(m);
    if (a < 1e-3) return QString::number(m * 1e6, 'g', 3) + " \u00b5m";
    if (a < 1.0) return QString::number(m * 1e3, 'g', 3) + " mm";
    if (a < 1e3) return QString::number(m, 'g', 3) + " m";
    return QString::number(m * 1e-3, 'g', 3) + " km";
}

struct AutomataLayer::Impl {
    vtkRenderer* renderer = nullptr;
    vtkNew<vtkPolyData> poly;
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> scalars;
    vtkNew<vtkFloatArray> radius;
    vtkNew<vtkPointGaussianMapper> mapper;
    vtkNew<vtkActor> actor;
    vtkNew<vtkLookupTable> continuous;
    vtkNew<vtkLookupTable> categorical;
    vtkNew<vtkScalarBarActor> bar;
    vtkNew<vtkTextActor> timeLabel;
    // Scale bar: a bracket drawn in display coordinates, with its label.
    vtkNew<vtkPolyData> scalePoly;
    vtkNew<vtkPolyDataMapper2D> scaleMapper;
    vtkNew<vtkActor2D> scaleActor;
    vtkNew<vtkTextActor> scaleLabel;

    Field field = Field::Pressure;
    DisplayUnit unit;
    double lo = 0.0, hi = 1.0; // SI
    bool isCategorical = false;
    double bounds[4] = {0, 0, 0, 0}; // xmin, xmax, ymin, ymax of the discs, m
    std::size_t count = 0;
    double minRadius = 0.0; // m, smallest disc of the snapshot
    QColor backgroundColour{26, 28, 34};
    QString timeText;
    QString caption;

    // Overlays: line sets in world coordinates at kOverlayZ (nearer the camera than the discs).
    struct Lines {
        vtkNew<vtkPolyData> poly;
        vtkNew<vtkPoints> points;
        vtkNew<vtkPolyDataMapper> mapper;
        vtkNew<vtkActor> actor;
        vtkIdType cells = -1; // segments the cell array was made for
        // Sets `segments` segments (2 points each, filled by the caller in points()).
        float* resize(vtkIdType segments) {
            points->SetNumberOfPoints(2 * segments);
            if (segments != cells) { // the connectivity only changes with the count
                vtkNew<vtkCellArray> lines;
                lines->AllocateExact(segments, 2 * segments);
                for (vtkIdType k = 0; k < segments; ++k) {
                    const vtkIdType ids[2] = {2 * k, 2 * k + 1};
                    lines->InsertNextCell(2, ids);
                }
                poly->SetLines(lines);
                cells = segments;
            }
            return segments ? static_cast<float*>(points->GetData()->GetVoidPointer(0)) : nullptr;
        }
        void modified() {
            points->Modified();
            poly->Modified();
        }
    };
    Lines arrows, cracks;
    vtkNew<vtkTextActor> arrowLabel;
    bool showArrows = false, showCracks = false;
    std::size_t arrowCount = 0, crackCount = 0;
    double arrowLength = 0.0, arrowSpeed = 0.0;
    QString arrowLegend;

    vtkLookupTable* lut() { return isCategorical ? categorical.Get() : continuous.Get(); }
    const vtkLookupTable* lut() const {
        return isCategorical ? categorical.Get() : continuous.Get();
    }
};

AutomataLayer::AutomataLayer(vtkRenderer* renderer) : d_(std::make_unique<Impl>()) {
    Impl& d = *d_;
    d.renderer = renderer;
    d.points->SetDataTypeToFloat();
    d.poly->SetPoints(d.points);
    d.scalars->SetName("field");
    d.radius->SetName("radius");
    d.poly->GetPointData()->SetScalars(d.scalars);
    d.poly->GetPointData()->AddArray(d.radius);

    // Diverging cool-to-warm map (Moreland 2009): zero pressure or velocity reads as neutral.
    vtkNew<vtkColorTransferFunction> ctf;
    ctf->SetColorSpaceToDiverging();
    ctf->AddRGBPoint(0.0, 0.230, 0.299, 0.754);
    ctf->AddRGBPoint(1.0, 0.706, 0.016, 0.150);
    d.continuous->SetNumberOfTableValues(256);
    for (int k = 0; k < 256; ++k) {
        double rgb[3];
        ctf->GetColor(k / 255.0, rgb);
        d.continuous->SetTableValue(k, rgb[0], rgb[1], rgb[2], 1.0);
    }
    d.continuous->Build();

    d.mapper->SetInputData(d.poly);
    d.mapper->SetScaleArray("radius");
    d.mapper->SetScaleFactor(1.0);
    d.mapper->SetSplatShaderCode(kDiscShader);
    d.mapper->EmissiveOff();
    d.mapper->ScalarVisibilityOn();
    d.mapper->SetScalarModeToUsePointData();
    d.mapper->UseLookupTableScalarRangeOn();
    d.mapper->SetLookupTable(d.continuous);
    d.actor->SetMapper(d.mapper);
    d.actor->GetProperty()->LightingOff();
    d.actor->GetProperty()->SetAmbient(0.0);
    d.actor->GetProperty()->SetDiffuse(1.0);
    d.actor->GetProperty()->SetSpecular(0.0);
    renderer->AddActor(d.actor);

    d.bar->SetLookupTable(d.continuous);
    d.bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    d.bar->GetPositionCoordinate()->SetValue(0.85, 0.10);
    d.bar->SetWidth(0.12);
    d.bar->SetHeight(0.76);
    d.bar->SetNumberOfLabels(5);
    d.bar->SetLabelFormat("%.3g");
    d.bar->UnconstrainedFontSizeOn();
    renderer->AddActor2D(d.bar);

    d.timeLabel->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    d.timeLabel->GetPositionCoordinate()->SetValue(0.02, 0.92);
    d.timeLabel->GetTextProperty()->SetColor(0.95, 0.95, 0.95);
    d.timeLabel->GetTextProperty()->SetFontFamilyToArial();
    renderer->AddActor2D(d.timeLabel);

    d.scalePoly->SetPoints(vtkNew<vtkPoints>());
    d.scalePoly->SetLines(vtkNew<vtkCellArray>());
    d.scaleMapper->SetInputData(d.scalePoly);
    vtkNew<vtkCoordinate> display;
    display->SetCoordinateSystemToDisplay();
    d.scaleMapper->SetTransformCoordinate(display);
    d.scaleActor->SetMapper(d.scaleMapper);
    d.scaleActor->GetProperty()->SetColor(0.95, 0.95, 0.95);
    d.scaleActor->GetProperty()->SetLineWidth(2.0);
    renderer->AddActor2D(d.scaleActor);
    d.scaleLabel->GetTextProperty()->SetColor(0.95, 0.95, 0.95);
    d.scaleLabel->GetTextProperty()->SetJustificationToCentered();
    renderer->AddActor2D(d.scaleLabel);

    auto setUpLines = [&](Impl::Lines& l, QRgb colour, double width) {
        l.points->SetDataTypeToFloat();
        l.poly->SetPoints(l.points);
        l.resize(0);
        l.mapper->SetInputData(l.poly);
        l.mapper->ScalarVisibilityOff();
        l.actor->SetMapper(l.mapper);
        l.actor->GetProperty()->SetColor(qRed(colour) / 255.0, qGreen(colour) / 255.0,
                                         qBlue(colour) / 255.0);
        l.actor->GetProperty()->LightingOff();
        l.actor->GetProperty()->SetAmbient(1.0);
        l.actor->GetProperty()->SetDiffuse(0.0);
        l.actor->GetProperty()->SetLineWidth(width);
        l.actor->SetVisibility(false);
        renderer->AddActor(l.actor);
    };
    setUpLines(d.cracks, kCrackColour, 3.0);
    setUpLines(d.arrows, kArrowColour, 2.0);
    d.arrowLabel->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    d.arrowLabel->GetPositionCoordinate()->SetValue(0.30, 0.03);
    d.arrowLabel->GetTextProperty()->SetColor(
        qRed(kArrowColour) / 255.0, qGreen(kArrowColour) / 255.0, qBlue(kArrowColour) / 255.0);
    d.arrowLabel->SetVisibility(false);
    renderer->AddActor2D(d.arrowLabel);

    setBackground(d.backgroundColour);
}

AutomataLayer::~AutomataLayer() {
    Impl& d = *d_;
    d.renderer->RemoveActor(d.actor);
    d.renderer->RemoveActor(d.arrows.actor);
    d.renderer->RemoveActor(d.cracks.actor);
    for (vtkProp* p : {static_cast<vtkProp*>(d.bar), static_cast<vtkProp*>(d.timeLabel),
                       static_cast<vtkProp*>(d.scaleActor), static_cast<vtkProp*>(d.scaleLabel),
                       static_cast<vtkProp*>(d.arrowLabel)})
        d.renderer->RemoveActor2D(p);
}

void AutomataLayer::setSnapshot(const Snapshot& s, Field f, const ColourRange& range) {
    Impl& d = *d_;
    const std::size_t n = s.automata();
    d.count = n;
    d.field = f;
    const bool has = s.hasField(f);
    const std::vector<float>& values = s.field(f);

    // Positions and radii, in place.
    d.points->SetNumberOfPoints(static_cast<vtkIdType>(n));
    auto* xyz = static_cast<float*>(d.points->GetData()->GetVoidPointer(0));
    d.radius->SetNumberOfTuples(static_cast<vtkIdType>(n));
    float* r = d.radius->GetPointer(0);
    double b[4] = {
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
    for (std::size_t k = 0; k < n; ++k) {
        xyz[3 * k] = s.x[k];
        xyz[3 * k + 1] = s.y[k];
        xyz[3 * k + 2] = 0.0f;
        r[k] = s.radius[k];
        b[0] = std::min(b[0], double(s.x[k] - s.radius[k]));
        b[1] = std::max(b[1], double(s.x[k] + s.radius[k]));
        b[2] = std::min(b[2], double(s.y[k] - s.radius[k]));
        b[3] = std::max(b[3], double(s.y[k] + s.radius[k]));
        const double v = has ? values[k] : 0.0;
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
    }
    if (n) std::copy(b, b + 4, d.bounds);
    d.minRadius =
        n ? static_cast<double>(*std::min_element(s.radius.begin(), s.radius.end())) : 0.0;

    // The colour scale.
    const FieldInfo& info = fieldInfo(f);
    d.isCategorical = info.categorical;
    if (!n) vmin = vmax = 0.0;
    if (d.isCategorical) {
        // One colour per index, annotated with the body's or material's name on the bar.
        const std::vector<std::string>& names = f == Field::Body ? s.bodyNames : s.materialNames;
        const int classes =
            std::max({1, static_cast<int>(std::lround(vmax)) + 1, static_cast<int>(names.size())});
        d.categorical->SetNumberOfTableValues(classes);
        d.categorical->ResetAnnotations();
        for (int k = 0; k < classes; ++k) {
            const double* c = kPalette[k % kPaletteSize];
            d.categorical->SetTableValue(k, c[0], c[1], c[2], 1.0);
            const std::string name = static_cast<std::size_t>(k) < names.size()
                                         ? names[static_cast<std::size_t>(k)]
                                         : std::to_string(k);
            d.categorical->SetAnnotation(vtkVariant(static_cast<double>(k)), name);
        }
        d.categorical->IndexedLookupOn();
        d.lo = 0.0;
        d.hi = classes - 1.0;
        d.unit = {1.0, ""};
    } else {
        if (range.automatic) {
            d.lo = vmin;
            d.hi = vmax;
            // Round-off around zero (a "-4.7e-12 Pa" end of the bar) reads as zero.
            const double span = std::max(std::abs(d.lo), std::abs(d.hi));
            if (std::abs(d.lo) < 1e-6 * span) d.lo = 0.0;
            if (std::abs(d.hi) < 1e-6 * span) d.hi = 0.0;
            // Below a field's noise floor (a scene at rest: +-0.005 Pa, damage +-1e-12) the
            // values are round-off: one colour, on a range of the floor's size.
            const QString unit = fieldInfo(f).unit;
            const double noise = unit == "Pa" ? 1e3 : unit == "m/s" ? 1e-3 : 1e-6;
            if (span < noise) {
                d.lo = vmin < 0.0 ? -noise : 0.0;
                d.hi = vmax > 0.0 || vmin >= 0.0 ? noise : 0.0;
            }
        } else {
            d.lo = range.min;
            d.hi = range.max;
        }
        if (!(d.hi > d.lo)) { // one value everywhere: centre it in a small range
            const double pad = std::max(std::abs(d.lo) * 0.05, 1e-12);
            d.lo -= pad;
            d.hi += pad;
        }
        d.unit = displayUnitFor(f, std::max(std::abs(d.lo), std::abs(d.hi)));
    }
    vtkLookupTable* lut = d.lut();
    lut->SetTableRange(d.lo * d.unit.scale, d.hi * d.unit.scale);
    lut->Build();
    d.mapper->SetLookupTable(lut);
    d.bar->SetLookupTable(lut);
    d.bar->SetNumberOfLabels(d.isCategorical ? 0 : 5); // categories are named by annotations
    d.bar->SetDrawAnnotations(d.isCategorical);
    d.bar->SetLabelFormat("%.3g");
    d.bar->SetTitle(wrappedTitle(barTitle()).toUtf8().constData());

    d.scalars->SetNumberOfTuples(static_cast<vtkIdType>(n));
    float* out = d.scalars->GetPointer(0);
    const auto scale = static_cast<float>(d.unit.scale);
    for (std::size_t k = 0; k < n; ++k) out[k] = has ? values[k] * scale : 0.0f;

    d.points->Modified();
    d.radius->Modified();
    d.scalars->Modified();
    d.poly->Modified();
    d.timeText = QString("t = %1   step %2").arg(formatTime(s.time)).arg(s.step);
    if (!s.isAvailable(f)) d.timeText += QString("   (%1: not in this scene)").arg(info.label);
    if (!d.caption.isEmpty()) d.timeText = d.caption;
    d.timeLabel->SetInput(d.timeText.toUtf8().constData());
    updateOverlays(s);
}

void AutomataLayer::updateOverlays(const Snapshot& s) {
    Impl& d = *d_;
    const std::size_t n = s.automata();

    // Cracks: the snapshot's segments as they are.
    const std::size_t cracks = d.showCracks ? s.crackCount() : 0;
    if (float* p = d.cracks.resize(static_cast<vtkIdType>(cracks))) {
        for (std::size_t k = 0; k < cracks; ++k) {
            const float* c = s.cracks.data() + 4 * k;
            float* q = p + 6 * k;
            q[0] = c[0];
            q[1] = c[1];
            q[2] = kOverlayZ;
            q[3] = c[2];
            q[4] = c[3];
            q[5] = kOverlayZ;
        }
    }
    d.cracks.modified();
    d.crackCount = cracks;
    d.cracks.actor->SetVisibility(cracks > 0);

    // Arrows: shaft and two barbs (3 segments) from every stride-th automaton's centre.
    const bool haveV = s.hasField(Field::VelocityX) && s.hasField(Field::VelocityY) &&
                       s.isAvailable(Field::VelocityX) && n > 0;
    double vmax = 0.0;
    if (d.showArrows && haveV) {
        const auto& vx = s.field(Field::VelocityX);
        const auto& vy = s.field(Field::VelocityY);
        for (std::size_t k = 0; k < n; ++k)
            vmax = std::max(vmax, std::hypot(double(vx[k]), double(vy[k])));
    }
    const bool show = d.showArrows && haveV && vmax > 0.0;
    const std::size_t stride = (n + kMaxArrows - 1) / kMaxArrows;
    const std::size_t count = show ? (n + stride - 1) / stride : 0;
    const double extent = std::max(d.bounds[1] - d.bounds[0], d.bounds[3] - d.bounds[2]);
    d.arrowLength = std::max(6.0 * d.minRadius, 0.05 * extent);
    d.arrowSpeed = vmax;
    if (float* p = d.arrows.resize(static_cast<vtkIdType>(3 * count))) {
        const auto& vx = s.field(Field::VelocityX);
        const auto& vy = s.field(Field::VelocityY);
        const double perSpeed = d.arrowLength / vmax;
        constexpr double kBarb = 0.3, kCos = 0.9063, kSin = 0.4226; // barbs at 25 degrees
        for (std::size_t a = 0; a < count; ++a) {
            const std::size_t k = a * stride;
            const double x0 = s.x[k], y0 = s.y[k];
            const double ux = vx[k] * perSpeed, uy = vy[k] * perSpeed;
            const double x1 = x0 + ux, y1 = y0 + uy;
            // Barbs: the reversed shaft direction rotated by +-25 degrees, kBarb of its length.
            const double bx = -kBarb * ux, by = -kBarb * uy;
            const double lx = x1 + kCos * bx - kSin * by, ly = y1 + kSin * bx + kCos * by;
            const double rx = x1 + kCos * bx + kSin * by, ry = y1 - kSin * bx + kCos * by;
            const double pts[6][2] = {{x0, y0}, {x1, y1}, {x1, y1}, {lx, ly}, {x1, y1}, {rx, ry}};
            float* q = p + 18 * a;
            for (int m = 0; m < 6; ++m) {
                q[3 * m] = static_cast<float>(pts[m][0]);
                q[3 * m + 1] = static_cast<float>(pts[m][1]);
                q[3 * m + 2] = kOverlayZ;
            }
        }
    }
    d.arrows.modified();
    d.arrowCount = count;
    d.arrows.actor->SetVisibility(count > 0);
    d.arrowLegend =
        show ? QString("velocity arrows: %1 = %2 m/s%3")
                   .arg(formatLength(d.arrowLength))
                   .arg(vmax, 0, 'g', 3)
                   .arg(stride > 1 ? QString(", 1 automaton in %1").arg(stride) : QString())
             : QString();
    d.arrowLabel->SetInput(d.arrowLegend.toUtf8().constData());
    d.arrowLabel->SetVisibility(show);
}

void AutomataLayer::setShowArrows(bool on) {
    d_->showArrows = on;
}
void AutomataLayer::setShowCracks(bool on) {
    d_->showCracks = on;
}
bool AutomataLayer::showArrows() const {
    return d_->showArrows;
}
bool AutomataLayer::showCracks() const {
    return d_->showCracks;
}
std::size_t AutomataLayer::arrowCount() const {
    return d_->arrowCount;
}
std::size_t AutomataLayer::crackCount() const {
    return d_->crackCount;
}
double AutomataLayer::arrowFullLength() const {
    return d_->arrowLength;
}
double AutomataLayer::arrowMaxSpeed() const {
    return d_->arrowSpeed;
}
QString AutomataLayer::arrowLegend() const {
    return d_->arrowLegend;
}

QString AutomataLayer::barTitle() const {
    const FieldInfo& info = fieldInfo(d_->field);
    return d_->unit.label.isEmpty() ? QString(info.label)
                                    : QString("%1 (%2)").arg(info.label, d_->unit.label);
}

QString AutomataLayer::timeText() const {
    return d_->timeText;
}

void AutomataLayer::setCaption(const QString& caption) {
    d_->caption = caption;
    if (!caption.isEmpty()) d_->timeText = caption;
    d_->timeLabel->SetInput(d_->timeText.toUtf8().constData());
}

void AutomataLayer::fitCamera(int w, int h) {
    Impl& d = *d_;
    if (!d.count || w <= 0 || h <= 0) return;
    // Room for the annotations: the discs go in the left 80 % of the width (the scalar bar is on
    // the right) and the middle 70 % of the height (time label above, scale bar below).
    constexpr double fw = 0.80, fh = 0.70;
    const double bw = std::max(d.bounds[1] - d.bounds[0], 1e-12);
    const double bh = std::max(d.bounds[3] - d.bounds[2], 1e-12);
    const double s = std::max(bw / (fw * w), bh / (fh * h)); // world metres per pixel
    const double cx = 0.5 * (d.bounds[0] + d.bounds[1]) + (0.5 - (0.02 + 0.5 * fw)) * w * s;
    const double cy = 0.5 * (d.bounds[2] + d.bounds[3]);
    vtkCamera* cam = d.renderer->GetActiveCamera();
    cam->ParallelProjectionOn();
    cam->SetFocalPoint(cx, cy, 0.0);
    cam->SetPosition(cx, cy, 1.0);
    cam->SetViewUp(0.0, 1.0, 0.0);
    cam->SetParallelScale(0.5 * h * s);
    d.renderer->ResetCameraClippingRange(cx - 1, cx + 1, cy - 1, cy + 1, -1.0, 1.0);
}

void AutomataLayer::updateAnnotations(int w, int h) {
    Impl& d = *d_;
    if (w <= 0 || h <= 0) return;
    // Text scales with the picture's smaller side, so that a narrow picture keeps it inside.
    const int font = std::max(12, std::min(w, h) / 30);
    d.timeLabel->GetTextProperty()->SetFontSize(font);
    d.scaleLabel->GetTextProperty()->SetFontSize(std::max(11, font - 2));
    d.arrowLabel->GetTextProperty()->SetFontSize(std::max(10, font - 3));
    d.bar->GetTitleTextProperty()->SetFontSize(std::max(11, font - 3));
    d.bar->GetLabelTextProperty()->SetFontSize(std::max(10, font - 4));
    d.bar->GetTitleTextProperty()->SetColor(0.95, 0.95, 0.95);
    d.bar->GetLabelTextProperty()->SetColor(0.95, 0.95, 0.95);

    // Discs are drawn at least kMinDiscPx in radius: a splat smaller than a pixel may cover no
    // pixel centre and vanish (a 2000-automaton chain fitted to the window is such a case).
    const double perPx = 2.0 * d.renderer->GetActiveCamera()->GetParallelScale() / h;
    constexpr double kMinDiscPx = 1.5;
    d.mapper->SetScaleFactor(d.minRadius > 0.0 ? std::max(1.0, kMinDiscPx * perPx / d.minRadius)
                                               : 1.0);

    // Scale bar: a nice length close to a fifth of the view, lower left.
    const double length = niceBelow(0.2 * w * perPx);
    const bool show = d.count > 0 && length > 0.0;
    d.scaleActor->SetVisibility(show);
    d.scaleLabel->SetVisibility(show);
    if (!show) return;
    const double px = length / perPx;
    const double x0 = 0.03 * w, y0 = 0.06 * h, tick = std::max(4.0, 0.012 * h);
    vtkPoints* pts = d.scalePoly->GetPoints();
    pts->SetNumberOfPoints(6);
    pts->SetPoint(0, x0, y0, 0);
    pts->SetPoint(1, x0 + px, y0, 0);
    pts->SetPoint(2, x0, y0 - tick, 0);
    pts->SetPoint(3, x0, y0 + tick, 0);
    pts->SetPoint(4, x0 + px, y0 - tick, 0);
    pts->SetPoint(5, x0 + px, y0 + tick, 0);
    vtkNew<vtkCellArray> lines;
    for (vtkIdType k = 0; k < 6; k += 2) {
        const vtkIdType ids[2] = {k, k + 1};
        lines->InsertNextCell(2, ids);
    }
    d.scalePoly->SetLines(lines);
    pts->Modified();
    d.scalePoly->Modified();
    d.scaleLabel->SetInput(formatLength(length).toUtf8().constData());
    d.scaleLabel->SetDisplayPosition(static_cast<int>(x0 + 0.5 * px),
                                     static_cast<int>(y0 + tick + 4));
}

bool AutomataLayer::empty() const {
    return d_->count == 0;
}
std::size_t AutomataLayer::automata() const {
    return d_->count;
}
double AutomataLayer::rangeMin() const {
    return d_->lo;
}
double AutomataLayer::rangeMax() const {
    return d_->hi;
}

QColor AutomataLayer::colourFor(double value) const {
    double rgb[3];
    const_cast<vtkLookupTable*>(d_->lut())->GetColor(value * d_->unit.scale, rgb);
    return QColor::fromRgbF(static_cast<float>(rgb[0]), static_cast<float>(rgb[1]),
                            static_cast<float>(rgb[2]));
}

void AutomataLayer::setBackground(const QColor& c) {
    d_->backgroundColour = c;
    d_->renderer->SetBackground(c.redF(), c.greenF(), c.blueF());
}

QColor AutomataLayer::background() const {
    return d_->backgroundColour;
}

} // namespace mca::ui
