// Film state <-> EXR uint channels: each double is split into its two 32-bit halves.
#include "apps/film_state.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace pivol {

namespace {

// Per pixel: sum R,G,B and sum_sq R,G,B as (hi, lo) word pairs, then count and taken, then
// the rounding errors of the sums (film.h) as word pairs. Images from before the error terms
// existed have none: read as zero, they resume as they were written.
std::vector<std::string> double_channel_names(const std::vector<const char*>& quantities) {
    std::vector<std::string> names;
    for (const char* quantity : quantities)
        for (const char* c : {"R", "G", "B"})
            for (const char* half : {"hi", "lo"}) names.push_back(std::string("state.") + quantity + c + "." + half);
    return names;
}
std::vector<std::string> state_channel_names() {
    std::vector<std::string> names = double_channel_names({"sum", "sumsq"});
    names.push_back("state.count");
    names.push_back("state.taken");
    return names;
}
std::vector<std::string> error_channel_names() { return double_channel_names({"sumerr", "sumsqerr"}); }
// The feature buffers' sums (feature_buffers.h): each value's sum and rounding error as word
// pairs, then the count of even-indexed samples.
std::vector<std::string> feature_channel_names() {
    std::vector<std::string> names;
    for (int v = 0; v < FeatureSums::k_values; ++v)
        for (const char* part : {"sum", "err"})
            for (const char* half : {"hi", "lo"})
                names.push_back("state.feature" + std::to_string(v) + "." + part + "." + half);
    names.push_back("state.evencount");
    return names;
}

void put_double(std::vector<RawChannel>& channels, int& k, size_t i, double value) {
    const uint64_t bits = std::bit_cast<uint64_t>(value);
    channels[k++].words[i] = uint32_t(bits >> 32);
    channels[k++].words[i] = uint32_t(bits);
}
double get_double(const std::vector<RawChannel>& channels, int& k, size_t i) {
    const uint64_t hi = channels[k++].words[i], lo = channels[k++].words[i];
    return std::bit_cast<double>(hi << 32 | lo);
}

template <typename PerPixel>
void for_each_pixel(int width, int height, PerPixel&& f) {
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) f(x, y, size_t(y) * width + x);
}

void append_feature_channels(const Film& film, std::vector<RawChannel>& channels) {
    const size_t first = channels.size();
    for (const std::string& name : feature_channel_names())
        channels.push_back({name, std::vector<uint32_t>(size_t(film.width()) * film.height())});
    for_each_pixel(film.width(), film.height(), [&](int x, int y, size_t i) {
        const FeatureSums& f = film.features(x, y);
        int k = int(first);
        for (int v = 0; v < FeatureSums::k_values; ++v) {
            put_double(channels, k, i, f.sum[v]);
            put_double(channels, k, i, f.err[v]);
        }
        channels[k].words[i] = f.even_count;
    });
}

void read_feature_channels(const std::string& path, Film& film) {
    const std::vector<RawChannel> channels = read_exr_raw_channels(path, feature_channel_names());
    for_each_pixel(film.width(), film.height(), [&](int x, int y, size_t i) {
        FeatureSums& f = film.features(x, y);
        int k = 0;
        for (int v = 0; v < FeatureSums::k_values; ++v) {
            f.sum[v] = get_double(channels, k, i);
            f.err[v] = get_double(channels, k, i);
        }
        f.even_count = channels[k].words[i];
    });
}

// A damaged or forged file's feature sums: not finite, or more even samples than samples.
void check_feature_state(const std::string& path, const Film& film, int x, int y) {
    const FeatureSums& f = film.features(x, y);
    const std::string where = "\"" + path + "\": pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") ";
    for (int v = 0; v < FeatureSums::k_values; ++v)
        if (!std::isfinite(f.sum[v]) || !std::isfinite(f.err[v]))
            throw std::runtime_error(where + "has a feature sum state.feature" + std::to_string(v) +
                                     " that is not finite");
    if (f.even_count > film.count(x, y))
        throw std::runtime_error(where + "counts " + std::to_string(f.even_count) +
                                 " even-indexed samples (state.evencount) of its " + std::to_string(film.count(x, y)) +
                                 " samples");
}

std::vector<RawChannel> state_channels(const Film& film) {
    std::vector<RawChannel> channels;
    std::vector<std::string> names = state_channel_names();
    for (const std::string& name : error_channel_names()) names.push_back(name);
    for (const std::string& name : names)
        channels.push_back({name, std::vector<uint32_t>(size_t(film.width()) * film.height())});
    for_each_pixel(film.width(), film.height(), [&](int x, int y, size_t i) {
        const Film::Pixel& p = film.pixel(x, y);
        int k = 0;
        for (const RGB* v : {&p.sum, &p.sum_sq})
            for (int c = 0; c < 3; ++c) put_double(channels, k, i, (*v)[c]);
        channels[k++].words[i] = p.count;
        channels[k++].words[i] = p.taken;
        for (const RGB* v : {&p.sum_err, &p.sum_sq_err})
            for (int c = 0; c < 3; ++c) put_double(channels, k, i, (*v)[c]);
    });
    if (film.has_features()) append_feature_channels(film, channels);
    return channels;
}

// The ranges a header records; a film rendered whole (no pivol:samples) is the range 0:end.
std::vector<SampleRange> recorded_ranges(const std::string& path, const ImageMetadata& metadata, const Film& film) {
    if (!metadata.count("pivol:samples")) return {{0, film.max_taken()}};
    const auto ranges = parse_sample_ranges(metadata_text(metadata, "pivol:samples"));
    if (!ranges)
        throw std::runtime_error("\"" + path + "\": its header's pivol:samples \"" +
                                 metadata_text(metadata, "pivol:samples") + "\" is not a list of ranges A:B");
    return *ranges;
}

// How many samples of `ranges` lie below the index `taken`: the most a pixel there can hold.
uint64_t samples_below(const std::vector<SampleRange>& ranges, uint32_t taken) {
    uint64_t n = 0;
    for (const SampleRange& r : ranges)
        if (taken > r.first) n += std::min(taken, r.end) - r.first;
    return n;
}

// What no render writes: the state of a damaged or forged file (see film_state.h).
void check_pixel_state(const std::string& path, const Film::Pixel& p, const std::vector<SampleRange>& ranges, int x,
                       int y) {
    const std::string where = "\"" + path + "\": pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") ";
    // The sums are non-negative; their rounding errors (film.h) may have either sign.
    const struct {
        const char* name;
        const RGB& value;
        bool signed_value;
    } sums[] = {{"sum", p.sum, false},
                {"sumsq", p.sum_sq, false},
                {"sumerr", p.sum_err, true},
                {"sumsqerr", p.sum_sq_err, true}};
    for (const auto& s : sums)
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(s.value[c]) || (!s.signed_value && s.value[c] < 0.0))
                throw std::runtime_error(where + "has state." + s.name + "RGB"[c] + " = " + std::to_string(s.value[c]) +
                                         ": sums of samples are finite and non-negative");
    if (p.count == 0 && (p.sum.max() > 0.0 || p.sum_sq.max() > 0.0))
        throw std::runtime_error(where + "counts no sample (state.count 0) but its sums are not zero");
    const uint32_t last =
        std::max_element(ranges.begin(), ranges.end(), [](const SampleRange& a, const SampleRange& b) {
            return a.end < b.end;
        })->end;
    if (p.taken > last)
        throw std::runtime_error(where + "stands at sample " + std::to_string(p.taken) + ", past its sample ranges " +
                                 sample_ranges_text(ranges));
    if (p.count > samples_below(ranges, p.taken))
        throw std::runtime_error(where + "counts " + std::to_string(p.count) + " samples, more than its samples " +
                                 sample_ranges_text(ranges) + " hold below its next sample " + std::to_string(p.taken));
}

}  // namespace

void write_film_exr(const std::string& path, const Film& film, const ImageMetadata& metadata, bool with_state) {
    const std::vector<float> mean = film.mean_rgb(), variance = film.variance_rgb();
    std::vector<ImageLayer> layers = {{"", &mean}, {"variance.", &variance}};
    FeatureImages features;
    if (film.has_features()) {
        features = film.feature_images();
        const std::vector<ImageLayer> feature_layers = {{"albedo.", &features.albedo},
                                                        {"normal.", &features.normal, "XYZ"},
                                                        {"", &features.depth, "Z"},
                                                        {"even.", &features.even},
                                                        {"odd.", &features.odd},
                                                        {"even.variance.", &features.even_variance},
                                                        {"odd.variance.", &features.odd_variance}};
        layers.insert(layers.end(), feature_layers.begin(), feature_layers.end());
    }
    write_exr(path, film.width(), film.height(), layers, metadata,
              with_state ? state_channels(film) : std::vector<RawChannel>{});
}

StoredFilm read_film_state(const std::string& path) {
    const ImageRGB image = read_exr(path);
    const bool with_features = has_exr_channel(path, feature_channel_names().front());
    StoredFilm stored{Film(image.width, image.height, with_features), image.metadata, {}};
    const std::vector<RawChannel> channels = read_exr_raw_channels(path, state_channel_names());
    std::vector<RawChannel> errors;
    if (has_exr_channel(path, error_channel_names().front()))
        errors = read_exr_raw_channels(path, error_channel_names());
    for_each_pixel(image.width, image.height, [&](int x, int y, size_t i) {
        Film::Pixel& p = stored.film.pixel(x, y);
        int k = 0;
        for (RGB* v : {&p.sum, &p.sum_sq})
            for (int c = 0; c < 3; ++c) (*v)[c] = get_double(channels, k, i);
        p.count = channels[k++].words[i];
        p.taken = channels[k].words[i];
        k = 0;
        if (!errors.empty())
            for (RGB* v : {&p.sum_err, &p.sum_sq_err})
                for (int c = 0; c < 3; ++c) (*v)[c] = get_double(errors, k, i);
    });
    if (with_features) read_feature_channels(path, stored.film);
    stored.ranges = recorded_ranges(path, stored.metadata, stored.film);
    for_each_pixel(image.width, image.height, [&](int x, int y, size_t) {
        check_pixel_state(path, stored.film.pixel(x, y), stored.ranges, x, y);
        if (with_features) check_feature_state(path, stored.film, x, y);
    });
    return stored;
}

}  // namespace pivol
