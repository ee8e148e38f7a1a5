// Plot: charts as PNG (Plot.hpp).
#include "Plot.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>

namespace mca::study {

namespace {

// 5x7 glyphs, one byte per row, bit 4 the leftmost pixel. Lower case is drawn as upper case.
const std::map<char, std::array<std::uint8_t, 7>>& font() {
    static const std::map<char, std::array<std::uint8_t, 7>> f = {
        {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
        {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
        {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
        {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
        {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
        {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
        {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
        {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
        {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
        {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
        {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
        {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
        {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
        {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
        {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
        {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
        {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
        {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
        {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
        {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
        {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
        {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
        {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
        {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
        {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
        {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
        {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
        {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
        {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
        {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
        {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
        {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
        {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
        {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
        {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
        {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
        {' ', {0, 0, 0, 0, 0, 0, 0}},
        {'.', {0, 0, 0, 0, 0, 0x0C, 0x0C}},
        {',', {0, 0, 0, 0, 0x0C, 0x04, 0x08}},
        {'-', {0, 0, 0, 0x1F, 0, 0, 0}},
        {'+', {0, 0x04, 0x04, 0x1F, 0x04, 0x04, 0}},
        {'/', {0, 0x01, 0x02, 0x04, 0x08, 0x10, 0}},
        {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
        {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
        {'[', {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}},
        {']', {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}},
        {'=', {0, 0, 0x1F, 0, 0x1F, 0, 0}},
        {':', {0, 0x0C, 0x0C, 0, 0x0C, 0x0C, 0}},
        {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
        {'_', {0, 0, 0, 0, 0, 0, 0x1F}},
        {'^', {0x04, 0x0A, 0x11, 0, 0, 0, 0}},
        {'*', {0, 0x04, 0x15, 0x0E, 0x15, 0x04, 0}},
        {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0, 0x04}},
    };
    return f;
}

struct Rgb {
    std::uint8_t r, g, b;
};

const Rgb kPalette[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44},  {148, 103, 189},
                        {255, 127, 14}, {140, 86, 75}, {23, 190, 207}, {127, 127, 127}};

class Canvas {
public:
    Canvas(int w, int h) : w_(w), h_(h), px_(std::size_t(w) * h * 3, 255) {}
    void set(int x, int y, Rgb c) {
        if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
        auto* p = &px_[(std::size_t(y) * w_ + x) * 3];
        p[0] = c.r, p[1] = c.g, p[2] = c.b;
    }
    void line(double x0, double y0, double x1, double y1, Rgb c, int thick = 1) {
        const int n = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
        for (int k = 0; k <= n; ++k) {
            const double t = n ? double(k) / n : 0.0;
            const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
            const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
            for (int dx = -(thick / 2); dx <= (thick - 1) / 2; ++dx)
                for (int dy = -(thick / 2); dy <= (thick - 1) / 2; ++dy) set(x + dx, y + dy, c);
        }
    }
    void disc(double cx, double cy, double r, Rgb c) {
        for (int y = int(cy - r) - 1; y <= int(cy + r) + 1; ++y)
            for (int x = int(cx - r) - 1; x <= int(cx + r) + 1; ++x)
                if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) set(x, y, c);
    }
    // Text with its top-left corner at (x, y); vertical: rotated a quarter turn anticlockwise,
    // (x, y) its bottom-left corner.
    void text(int x, int y, const std::string& s, Rgb c, int scale = 2, bool vertical = false) {
        int pos = 0;
        for (char ch : s) {
            const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
            auto it = font().find(u);
            if (it == font().end()) it = font().find('?');
            for (int row = 0; row < 7; ++row)
                for (int col = 0; col < 5; ++col) {
                    if (!(it->second[row] & (0x10 >> col))) continue;
                    for (int sy = 0; sy < scale; ++sy)
                        for (int sx = 0; sx < scale; ++sx) {
                            const int gx = pos + col * scale + sx, gy = row * scale + sy;
                            if (vertical)
                                set(x + gy, y - gx, c);
                            else
                                set(x + gx, y + gy, c);
                        }
                }
            pos += 6 * scale;
        }
    }
    static int textWidth(const std::string& s, int scale = 2) {
        return static_cast<int>(s.size()) * 6 * scale;
    }
    bool writePng(const std::string& file) const {
        std::vector<std::uint8_t> raw;
        raw.reserve(std::size_t(h_) * (w_ * 3 + 1));
        for (int y = 0; y < h_; ++y) {
            raw.push_back(0); // filter: none
            raw.insert(raw.end(), px_.begin() + std::ptrdiff_t(y) * w_ * 3,
                       px_.begin() + std::ptrdiff_t(y + 1) * w_ * 3);
        }
        uLongf zsize = compressBound(static_cast<uLong>(raw.size()));
        std::vector<std::uint8_t> z(zsize);
        if (compress2(z.data(), &zsize, raw.data(), static_cast<uLong>(raw.size()), 9) != Z_OK)
            return false;
        z.resize(zsize);
        std::string out("\x89PNG\r\n\x1a\n", 8);
        auto be32 = [](std::string& s, std::uint32_t v) {
            for (int k = 3; k >= 0; --k) s += static_cast<char>((v >> (8 * k)) & 0xFF);
        };
        auto chunk = [&](const char* type, const std::string& data) {
            be32(out, static_cast<std::uint32_t>(data.size()));
            std::string td = std::string(type, 4) + data;
            out += td;
            be32(out, static_cast<std::uint32_t>(
                          crc32(0, reinterpret_cast<const Bytef*>(td.data()), uInt(td.size()))));
        };
        std::string ihdr;
        be32(ihdr, static_cast<std::uint32_t>(w_));
        be32(ihdr, static_cast<std::uint32_t>(h_));
        ihdr += std::string("\x08\x02\x00\x00\x00", 5); // 8 bit RGB, deflate, no interlace
        chunk("IHDR", ihdr);
        chunk("IDAT", std::string(z.begin(), z.end()));
        chunk("IEND", "");
        const std::string partial = file + ".partial";
        std::ofstream f(partial, std::ios::binary | std::ios::trunc);
        f << out;
        f.close();
        if (!f) return false;
        return std::rename(partial.c_str(), file.c_str()) == 0;
    }

private:
    int w_, h_;
    std::vector<std::uint8_t> px_;
};

// Tick positions at 1, 2 or 5 times a power of ten, about `target` of them.
std::vector<double> ticks(double lo, double hi, int target) {
    const double raw = (hi - lo) / target;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    std::vector<double> t;
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
        t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    return t;
}

std::string tickLabel(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

} // namespace

bool writeChartPng(const Chart& chart, const std::string& file, int width, int height) {
    Canvas c(width, height);
    const Rgb black{0, 0, 0}, grey{220, 220, 220};
    const int left = 110, right = 30, top = 50, bottom = 80;
    // Data range, with the error bars and 5 % margins.
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const Series& s : chart.series)
        for (std::size_t k = 0; k < s.x.size(); ++k) {
            if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
            const double e = k < s.err.size() && std::isfinite(s.err[k]) ? s.err[k] : 0.0;
            x0 = std::min(x0, s.x[k]), x1 = std::max(x1, s.x[k]);
            y0 = std::min(y0, s.y[k] - e), y1 = std::max(y1, s.y[k] + e);
        }
    for (double v : chart.vlines) x0 = std::min(x0, v), x1 = std::max(x1, v);
    if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    if (x1 - x0 <= 0)
        x0 -= 0.5 * std::max(1e-12, std::abs(x0)), x1 += 0.5 * std::max(1e-12, std::abs(x1));
    if (y1 - y0 <= 0)
        y0 -= 0.5 * std::max(1e-12, std::abs(y0)), y1 += 0.5 * std::max(1e-12, std::abs(y1));
    const double mx = 0.05 * (x1 - x0), my = 0.08 * (y1 - y0);
    x0 -= mx, x1 += mx, y0 -= my, y1 += my;
    const double pw = width - left - right, ph = height - top - bottom;
    auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
    auto Y = [&](double y) { return top + (y1 - y) / (y1 - y0) * ph; };
    for (double t : ticks(x0, x1, 6)) {
        c.line(X(t), top, X(t), top + ph, grey);
        c.line(X(t), top + ph, X(t), top + ph + 6, black);
        const std::string l = tickLabel(t);
        c.text(static_cast<int>(X(t)) - Canvas::textWidth(l) / 2, top + int(ph) + 12, l, black);
    }
    for (double t : ticks(y0, y1, 6)) {
        c.line(left, Y(t), left + pw, Y(t), grey);
        c.line(left - 6, Y(t), left, Y(t), black);
        const std::string l = tickLabel(t);
        c.text(left - 10 - Canvas::textWidth(l), static_cast<int>(Y(t)) - 7, l, black);
    }
    c.line(left, top, left, top + ph, black, 2);
    c.line(left, top + ph, left + pw, top + ph, black, 2);
    c.line(left, top, left + pw, top, black);
    c.line(left + pw, top, left + pw, top + ph, black);
    c.text(left + int(pw) / 2 - Canvas::textWidth(chart.xLabel) / 2, height - 34, chart.xLabel,
           black);
    c.text(12, top + int(ph) / 2 + Canvas::textWidth(chart.yLabel) / 2, chart.yLabel, black, 2,
           true);
    c.text(left + int(pw) / 2 - Canvas::textWidth(chart.title) / 2, 14, chart.title, black);
    for (double v : chart.vlines)
        for (double y = top; y < top + ph; y += 8) c.line(X(v), y, X(v), y + 4, {100, 100, 100}, 2);
    int legendY = top + 8;
    for (std::size_t si = 0; si < chart.series.size(); ++si) {
        const Series& s = chart.series[si];
        const Rgb col = kPalette[si % (sizeof kPalette / sizeof kPalette[0])];
        if (s.line) {
            for (std::size_t k = 1; k < s.x.size(); ++k)
                if (std::isfinite(s.y[k - 1]) && std::isfinite(s.y[k]))
                    c.line(X(s.x[k - 1]), Y(s.y[k - 1]), X(s.x[k]), Y(s.y[k]), col, 2);
        } else {
            for (std::size_t k = 0; k < s.x.size(); ++k) {
                if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
                if (k < s.err.size() && std::isfinite(s.err[k]) && s.err[k] > 0) {
                    c.line(X(s.x[k]), Y(s.y[k] - s.err[k]), X(s.x[k]), Y(s.y[k] + s.err[k]), col,
                           2);
                    c.line(X(s.x[k]) - 5, Y(s.y[k] - s.err[k]), X(s.x[k]) + 5, Y(s.y[k] - s.err[k]),
                           col, 2);
                    c.line(X(s.x[k]) - 5, Y(s.y[k] + s.err[k]), X(s.x[k]) + 5, Y(s.y[k] + s.err[k]),
                           col, 2);
                }
                c.disc(X(s.x[k]), Y(s.y[k]), 4.5, col);
            }
        }
        if (!s.label.empty()) {
            const int lx = left + int(pw) - 24 - Canvas::textWidth(s.label);
            if (s.line)
                c.line(lx - 30, legendY + 7, lx - 8, legendY + 7, col, 2);
            else
                c.disc(lx - 18, legendY + 7, 4.5, col);
            c.text(lx, legendY, s.label, black);
            legendY += 22;
        }
    }
    return c.writePng(file);
}

} // namespace mca::study
