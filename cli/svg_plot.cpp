#include "cli/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace avis::cli {

namespace {

std::string esc(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '<') o += "&lt;";
        else if (c == '>') o += "&gt;";
        else if (c == '&') o += "&amp;";
        else o += c;
    }
    return o;
}

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2", "#7f7f7f"};

}  // namespace

std::string svg_plot(const PlotAxes& ax, const std::vector<PlotSeries>& series) {
    const double W = 720, H = 480, L = 80, R = 180, T = 40, B = 60;  // plot area [L, W-R] x [T, H-B]
    auto tx = [&](double v) { return ax.logx ? std::log10(v) : v; };
    auto ty = [&](double v) { return ax.logy ? std::log10(v) : v; };
    auto usable = [&](const std::pair<double, double>& p) {
        return std::isfinite(p.first) && std::isfinite(p.second) && (!ax.logx || p.first > 0) && (!ax.logy || p.second > 0);
    };
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const PlotSeries& s : series)
        for (const auto& p : s.points)
            if (usable(p)) {
                x0 = std::min(x0, tx(p.first)), x1 = std::max(x1, tx(p.first));
                y0 = std::min(y0, ty(p.second)), y1 = std::max(y1, ty(p.second));
            }
    if (!(x0 <= x1)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    // Whole decades on log axes; a margin on linear ones.
    auto widen = [](double& a, double& b, bool log) {
        if (log) {
            a = std::floor(a), b = std::ceil(b);
            if (a == b) b = a + 1;
        } else {
            const double m = a == b ? 1 : 0.05 * (b - a);
            a -= m, b += m;
        }
    };
    widen(x0, x1, ax.logx);
    widen(y0, y1, ax.logy);
    auto px = [&](double v) { return L + (tx(v) - x0) / (x1 - x0) * (W - L - R); };
    auto py = [&](double v) { return H - B - (ty(v) - y0) / (y1 - y0) * (H - T - B); };

    std::string o = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(W) + "\" height=\"" + num(H) +
                    "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    o += "<text x=\"" + num(W / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + esc(ax.title) + "</text>\n";
    o += "<rect x=\"" + num(L) + "\" y=\"" + num(T) + "\" width=\"" + num(W - L - R) + "\" height=\"" + num(H - T - B) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
    // Ticks: every decade on a log axis (at most 12 labels), else 5 even steps.
    auto ticks = [](double a, double b, bool log) {
        std::vector<double> t;
        if (log) {
            const int step = std::max(1, int(std::ceil((b - a) / 12)));
            for (double e = a; e <= b + 1e-9; e += step) t.push_back(std::pow(10.0, e));
        } else {
            for (int k = 0; k <= 5; ++k) t.push_back(a + (b - a) * k / 5);
        }
        return t;
    };
    for (double v : ticks(x0, x1, ax.logx)) {
        const double x = px(v);
        o += "<line x1=\"" + num(x) + "\" y1=\"" + num(T) + "\" x2=\"" + num(x) + "\" y2=\"" + num(H - B) +
             "\" stroke=\"#ddd\"/>\n<text x=\"" + num(x) + "\" y=\"" + num(H - B + 16) + "\" text-anchor=\"middle\">" + num(v) +
             "</text>\n";
    }
    for (double v : ticks(y0, y1, ax.logy)) {
        const double y = py(v);
        o += "<line x1=\"" + num(L) + "\" y1=\"" + num(y) + "\" x2=\"" + num(W - R) + "\" y2=\"" + num(y) +
             "\" stroke=\"#ddd\"/>\n<text x=\"" + num(L - 6) + "\" y=\"" + num(y + 4) + "\" text-anchor=\"end\">" + num(v) +
             "</text>\n";
    }
    o += "<text x=\"" + num((L + W - R) / 2) + "\" y=\"" + num(H - 18) + "\" text-anchor=\"middle\">" + esc(ax.xlabel) + "</text>\n";
    o += "<text transform=\"translate(18," + num((T + H - B) / 2) + ") rotate(-90)\" text-anchor=\"middle\">" + esc(ax.ylabel) +
         "</text>\n";
    for (size_t k = 0; k < series.size(); ++k) {
        const char* c = kColors[k % (sizeof kColors / sizeof *kColors)];
        std::vector<std::pair<double, double>> pts;
        for (const auto& p : series[k].points)
            if (usable(p)) pts.push_back(p);
        std::sort(pts.begin(), pts.end());
        std::string line;
        for (const auto& p : pts) {
            line += num(px(p.first)) + "," + num(py(p.second)) + " ";
            o += "<circle cx=\"" + num(px(p.first)) + "\" cy=\"" + num(py(p.second)) + "\" r=\"3\" fill=\"" + c + "\"/>\n";
        }
        if (series[k].line && pts.size() > 1) o += "<polyline points=\"" + line + "\" fill=\"none\" stroke=\"" + c + "\" stroke-width=\"1.5\"/>\n";
        const double ly = T + 10 + 18 * double(k);
        o += "<line x1=\"" + num(W - R + 12) + "\" y1=\"" + num(ly) + "\" x2=\"" + num(W - R + 32) + "\" y2=\"" + num(ly) +
             "\" stroke=\"" + c + "\" stroke-width=\"2\"/>\n<text x=\"" + num(W - R + 38) + "\" y=\"" + num(ly + 4) + "\">" +
             esc(series[k].name) + "</text>\n";
    }
    return o + "</svg>\n";
}

}  // namespace avis::cli
