// RGB-D rendering by ray casting (see camera.hpp).
#include "trav_costmap/sim/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <thread>

#include "random.hpp"
#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::sim {

Eigen::Matrix3d opticalToLink() {
  Eigen::Matrix3d r;
  // columns: optical x (right) → -y link, optical y (down) → -z link, optical z (forward) → x link
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return r;
}

RgbdCamera::RgbdCamera(const CameraConfig& config, const Eigen::Isometry3d& base_from_camera, std::uint64_t seed)
    : config_(config), base_from_camera_(base_from_camera), seed_(seed) {
  if (config.width < 1 || config.height < 1)
    throw std::invalid_argument("camera: width and height must be >= 1 px (a camera needs rays)");
  if (!(config.hfov_deg > 1 && config.hfov_deg < 170 && config.vfov_deg > 1 && config.vfov_deg < 170))
    throw std::invalid_argument("camera: hfov_deg and vfov_deg must be in (1, 170) deg");
  if (!(config.max_range > config.min_range && config.min_range >= 0))
    throw std::invalid_argument("camera: needs 0 <= min_range < max_range");
  fx_ = 0.5 * config.width / std::tan(0.5 * config.hfov_deg * M_PI / 180.0);
  fy_ = 0.5 * config.height / std::tan(0.5 * config.vfov_deg * M_PI / 180.0);
  cx_ = 0.5 * config.width;
  cy_ = 0.5 * config.height;
  rays_opt_.resize(std::size_t(config.width) * config.height);
  for (int v = 0; v < config.height; ++v)
    for (int u = 0; u < config.width; ++u)
      rays_opt_[std::size_t(v) * config.width + u] =
          Eigen::Vector3f(float((u + 0.5 - cx_) / fx_), float((v + 0.5 - cy_) / fy_), 1.0f);
  texture_.resize(std::size_t(kTex) * kTex);
  for (int j = 0; j < kTex; ++j)
    for (int i = 0; i < kTex; ++i)
      texture_[std::size_t(j) * kTex + i] =
          float(0.6 * detail::valueNoise(i / 8.0, j / 8.0, seed) + 0.4 * detail::valueNoise(i / 2.0, j / 2.0, seed + 1));
  detail::Rng rng(detail::hash3(seed, 0x6761, 0));
  gaussian_.resize(kGauss);
  for (auto& g : gaussian_) g = float(rng.normal());
  // The sun of this seed: any azimuth, 30-65 deg above the horizon.
  detail::Rng sun_rng(detail::hash3(seed, 0x73756eu, 0));
  const double azimuth = sun_rng.uniform(0.0, 2.0 * M_PI);
  const double elevation = sun_rng.uniform(30.0, 65.0) * M_PI / 180.0;
  sun_ = Eigen::Vector3f(float(std::cos(elevation) * std::cos(azimuth)), float(std::cos(elevation) * std::sin(azimuth)),
                         float(std::sin(elevation)));
}

namespace {

/// Natural albedo of each class [0, 255] and how much it varies between objects (relative).
/// Deliberately not the display colours: grass, bush and canopy are all greens whose ranges overlap
/// once per-object variation, texture and light are applied, so colour alone does not tell them apart.
struct Appearance {
  float r, g, b;
  float object_var;   ///< per-object (terrain: per ~3 m patch) brightness variation, +-
  float texture_amp;  ///< texture contrast
  float texture_freq; ///< texture cycles per metre (times the table's 1/8 lattice)
};
constexpr Appearance kAppearance[kNumSemanticClasses] = {
    {128, 128, 128, 0.00f, 0.00f, 1.0f},  // unknown (never hit)
    {118, 94, 66, 0.20f, 0.22f, 6.0f},    // ground
    {148, 128, 98, 0.15f, 0.15f, 5.0f},   // trail
    {98, 128, 58, 0.22f, 0.30f, 12.0f},   // low_grass
    {92, 118, 52, 0.22f, 0.35f, 20.0f},   // high_grass
    {128, 122, 112, 0.18f, 0.25f, 10.0f}, // stone
    {112, 108, 104, 0.22f, 0.25f, 4.0f},  // rock
    {78, 110, 50, 0.25f, 0.35f, 9.0f},    // bush
    {88, 68, 48, 0.20f, 0.30f, 14.0f},    // trunk
    {100, 80, 60, 0.20f, 0.30f, 10.0f},   // fallen_trunk
    {70, 108, 52, 0.25f, 0.35f, 7.0f},    // canopy
};

}  // namespace

void RgbdCamera::shade(const RayCaster& caster, const Eigen::Vector3f& p, const RayHit& hit, std::uint64_t key,
                       float exposure, std::uint8_t* px) const {
  // Shadow rays stop at the first occluder and go 25 m at most (the tallest crowns at the lowest sun).
  const std::uint8_t label = hit.label < kNumSemanticClasses ? hit.label : 0;
  const Appearance& a = kAppearance[label];
  // Per-object tint: objects get their own brightness and a small hue shift; the terrain gets them
  // from a coarse noise over the ground, so one class never has one colour.
  float tint[3];
  if (hit.object >= 0) {
    detail::Rng r(detail::hash3(seed_, std::uint64_t(hit.object), 0x74696e74u));
    const float b = 1.0f + a.object_var * float(r.uniform(-1.0, 1.0));
    for (float& t : tint) t = b * float(1.0 + 0.10 * r.uniform(-1.0, 1.0));
  } else {
    const int ci = int(std::floor(p.x() * 2.7f)) & (kTex - 1), cj = int(std::floor(p.y() * 2.7f)) & (kTex - 1);
    const float n0 = texture_[std::size_t(cj) * kTex + ci];
    const float n1 = texture_[std::size_t(ci) * kTex + cj];
    const float b = 1.0f + a.object_var * n0;
    tint[0] = b * (1.0f + 0.08f * n1);
    tint[1] = b;
    tint[2] = b * (1.0f - 0.08f * n1);
  }
  // Texture: the noise table sampled on the surface at the class's own frequency.
  const float fq = a.texture_freq;
  const int ti = int(std::floor((p.x() + p.z() * 0.5f) * fq + label * 37)) & (kTex - 1);
  const int tj = int(std::floor((p.y() - p.z() * 0.5f) * fq + label * 91)) & (kTex - 1);
  const float tex = 1.0f + a.texture_amp * texture_[std::size_t(tj) * kTex + ti];
  // Sun: Lambert term, zero in the shadow of anything between the point and the sun; sky light
  // (slightly blue) everywhere.
  float direct = std::max(0.0f, hit.normal.dot(sun_));
  if (direct > 0.0f && config_.shadows &&
      caster.occluded(p + 0.03f * hit.normal, sun_, 0.0f, 25.0f, detail::splitmix64(key ^ 0x5348u)))
    direct = 0.0f;
  const float sky[3] = {0.30f, 0.33f, 0.40f};
  const float sun_rgb[3] = {0.80f, 0.76f, 0.68f};
  const float base[3] = {a.r, a.g, a.b};
  const float noise = 4.0f * gaussian_[(key >> 8) & (kGauss - 1)];
  for (int c = 0; c < 3; ++c) {
    const float v = base[c] * tint[c] * tex * (sky[c] + sun_rgb[c] * direct) * exposure * 1.25f + noise;
    px[c] = std::uint8_t(std::clamp(v, 0.0f, 255.0f));
  }
}

struct RgbdCamera::FrameView {
  Eigen::Matrix3f R_world_opt, R_base_opt;  ///< optical frame in the world and in base_link
  Eigen::Vector3f t_base_cam, origin;       ///< camera in base_link, in the world
  float exposure = 1;                       ///< this frame's auto-exposure factor
  double sigma_k = 0;                       ///< depth noise: sigma_z = sigma_k * z^2
  std::uint64_t frame_key = 0;              ///< seeds the per-pixel noise keys
  float zmin = 0, zmax = 0;                 ///< depth range [m]
};

void RgbdCamera::startFrame(const Eigen::Isometry3d& world_from_base, std::int64_t stamp_ns, std::uint64_t index,
                            CameraFrame& f) const {
  const std::size_t N = std::size_t(config_.width) * config_.height;
  f.stamp_ns = stamp_ns;
  f.index = index;
  f.width = config_.width;
  f.height = config_.height;
  f.fx = fx_;
  f.fy = fy_;
  f.cx = cx_;
  f.cy = cy_;
  f.rgb.assign(N * 3, 0);
  f.depth.assign(N, 0.0f);
  f.semantic.assign(N, semantic::kUnknown);
  f.cloud.clear();
  f.cloud.reserve(N);
  f.world_from_base = world_from_base;
  f.base_from_camera = base_from_camera_;
}

namespace {

/// Sky: a vertical gradient, brighter at the horizon.
void paintSky(const Eigen::Vector3f& dir, std::uint8_t* px) {
  const float up = std::clamp(dir.z(), 0.0f, 1.0f);
  px[0] = std::uint8_t(170 - 60 * up);
  px[1] = std::uint8_t(200 - 40 * up);
  px[2] = std::uint8_t(240 - 10 * up);
}

/// The cloud point of a hit of class `label` at base_link position `pb`.
SemanticPoint cloudPoint(const Eigen::Vector3f& pb, std::uint8_t label) {
  SemanticPoint sp;
  sp.x = pb.x();
  sp.y = pb.y();
  sp.z = pb.z();
  sp.rgba = packedColor(label) | 0xFF000000u;
  sp.label = label;
  return sp;
}

}  // namespace

void RgbdCamera::renderPixels(const RayCaster& caster, const FrameView& view, std::size_t i0, std::size_t i1,
                              CameraFrame& f, SemanticCloud::VectorType& points) const {
  for (std::size_t i = i0; i < i1; ++i) {
    const Eigen::Vector3f& ro = rays_opt_[i];
    const float len = ro.norm();
    const Eigen::Vector3f dir = (view.R_world_opt * ro) / len;
    // Range limits are on z, the ray's length is z·len.
    RayHit hit;
    const std::uint64_t key = detail::splitmix64(view.frame_key ^ i);
    std::uint8_t* px = &f.rgb[3 * i];
    if (!caster.cast(view.origin, dir, view.zmin * len, view.zmax * len, key, hit)) {
      paintSky(dir, px);
      continue;
    }
    const float z = hit.t / len;
    const float gauss = gaussian_[(key >> 20) & (kGauss - 1)];
    const float zn = float(z + view.sigma_k * z * z * gauss);
    f.semantic[i] = hit.label;
    const Eigen::Vector3f p = view.origin + hit.t * dir;
    shade(caster, p, hit, key, view.exposure, px);
    if (zn < view.zmin || zn > view.zmax) continue;
    f.depth[i] = zn;
    points.push_back(cloudPoint(view.t_base_cam + view.R_base_opt * (ro * zn), hit.label));
  }
}

void RgbdCamera::renderAllPixels(const RayCaster& caster, const FrameView& view, CameraFrame& f) const {
  // Pixels are independent and their noise is keyed by pixel index, so any split over threads
  // gives the same frame; the cloud is joined in pixel order.
  const int W = config_.width, H = config_.height;
  const int threads = std::max(1, std::min(config_.threads, H));
  if (threads == 1) {
    renderPixels(caster, view, 0, std::size_t(W) * H, f, f.cloud.points);
    return;
  }
  std::vector<SemanticCloud::VectorType> parts(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k) {
    const std::size_t i0 = std::size_t(H) * std::size_t(k) / std::size_t(threads) * std::size_t(W);
    const std::size_t i1 = std::size_t(H) * std::size_t(k + 1) / std::size_t(threads) * std::size_t(W);
    parts[std::size_t(k)].reserve(i1 - i0);
    pool.emplace_back([&, i0, i1, k] { renderPixels(caster, view, i0, i1, f, parts[std::size_t(k)]); });
  }
  for (auto& t : pool) t.join();
  for (const auto& p : parts) f.cloud.points.insert(f.cloud.points.end(), p.begin(), p.end());
}

void RgbdCamera::render(const RayCaster& caster, const World& world, const Eigen::Isometry3d& world_from_base,
                        std::int64_t stamp_ns, std::uint64_t index, CameraFrame& f) const {
  startFrame(world_from_base, stamp_ns, index, f);
  const Eigen::Isometry3d world_from_cam = world_from_base * base_from_camera_;
  FrameView view;
  view.R_world_opt = (world_from_cam.linear() * opticalToLink()).cast<float>();
  view.R_base_opt = (base_from_camera_.linear() * opticalToLink()).cast<float>();
  view.t_base_cam = base_from_camera_.translation().cast<float>();
  view.origin = world_from_cam.translation().cast<float>();
  // Exposure varies a little from frame to frame (auto-exposure of a real camera).
  view.exposure = float(0.9 + 0.2 * detail::toUnit(detail::hash3(seed_, index, 0x657870u)));
  view.sigma_k = config_.noise_subpixel / (fx_ * config_.baseline);  // σ_z = k·z²
  view.frame_key = detail::hash3(seed_, index, 0x63616du);
  view.zmin = float(config_.min_range);
  view.zmax = float(config_.max_range);
  renderAllPixels(caster, view, f);
  f.cloud.width = std::uint32_t(f.cloud.size());
  f.cloud.height = 1;
  f.cloud.is_dense = true;
}

}  // namespace trav_costmap::sim
