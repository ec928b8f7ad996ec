// Checkpoint files (checkpoint.hpp): serialisation, validation, atomic write.
#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "io/atomic_file.hpp"

namespace cylpack::io {
namespace {

constexpr std::uint32_t byte_order_mark = 0x01020304u;
constexpr std::size_t header_size = 8 + 4 + 4 + 8 + 8 + 8;

// Appends plain values as their bytes in memory (little-endian on every host we build for; the
// byte-order mark in the header refuses a file from any other).
class Writer {
  public:
    template <class T>
    void value(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* bytes = reinterpret_cast<const char*>(&v);
        out_.append(bytes, sizeof v);
    }
    void vec(Vec3 v) {
        value(v.x);
        value(v.y);
        value(v.z);
    }
    void quat(Quat q) {
        value(q.w);
        value(q.x);
        value(q.y);
        value(q.z);
    }
    void flag(bool b) { value(static_cast<std::uint8_t>(b ? 1 : 0)); }
    void text(std::string_view s) {
        value(static_cast<std::uint64_t>(s.size()));
        out_.append(s);
    }
    void doubles(const std::vector<double>& v) {
        value(static_cast<std::uint64_t>(v.size()));
        for (double d : v) value(d);
    }
    void vecs(const std::vector<Vec3>& v) {
        value(static_cast<std::uint64_t>(v.size()));
        for (Vec3 x : v) vec(x);
    }
    void quats(const std::vector<Quat>& v) {
        value(static_cast<std::uint64_t>(v.size()));
        for (Quat q : v) quat(q);
    }
    void geometry(const ContactGeometry& g) {
        flag(g.touching);
        value(static_cast<std::uint8_t>(g.scenario));
        value(g.overlap);
        vec(g.normal);
        vec(g.point);
    }
    void warm_start(const WarmStart& w) {
        value(w.level);
        value(static_cast<std::uint8_t>(w.zone_i));
        value(static_cast<std::uint8_t>(w.zone_j));
    }
    void history(const ContactHistory& h) { vec(h.tangential_displacement); }
    void force(const ContactForce& f) {
        vec(f.force_on_i);
        vec(f.torque_on_i);
        vec(f.torque_on_j);
        history(f.history);
        value(f.normal_force);
        vec(f.tangential_force);
        flag(f.sliding);
    }
    std::string& bytes() { return out_; }

  private:
    std::string out_;
};

// Reads what Writer wrote; every read checks the remaining length first and throws a
// CheckpointError naming the file and the field, so a truncated payload is never half-used.
class Reader {
  public:
    Reader(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw CheckpointError(source_ + ": corrupt checkpoint: " + what);
    }
    void need(std::size_t n, const char* field) const {
        if (bytes_.size() - at_ < n) {
            std::ostringstream message;
            message << "truncated in " << field << " (needs " << n << " bytes at offset " << at_
                    << ", " << bytes_.size() - at_ << " left)";
            fail(message.str());
        }
    }
    template <class T>
    T value(const char* field) {
        need(sizeof(T), field);
        T v;
        std::memcpy(&v, bytes_.data() + at_, sizeof v);
        at_ += sizeof v;
        return v;
    }
    Vec3 vec(const char* field) {
        Vec3 v;
        v.x = value<double>(field);
        v.y = value<double>(field);
        v.z = value<double>(field);
        return v;
    }
    Quat quat(const char* field) {
        Quat q;
        q.w = value<double>(field);
        q.x = value<double>(field);
        q.y = value<double>(field);
        q.z = value<double>(field);
        return q;
    }
    bool flag(const char* field) {
        const auto b = value<std::uint8_t>(field);
        if (b > 1) fail(std::string("flag ") + field + " is " + std::to_string(b));
        return b == 1;
    }
    // A count of elements of element_size bytes each, checked against what is left so that a
    // corrupt count cannot make the reader allocate without bound.
    std::size_t count(const char* field, std::size_t element_size) {
        const auto n = value<std::uint64_t>(field);
        if (element_size > 0 && n > (bytes_.size() - at_) / element_size) {
            fail(std::string("count of ") + field + " (" + std::to_string(n) +
                 ") is larger than the rest of the file");
        }
        return static_cast<std::size_t>(n);
    }
    std::string text(const char* field) {
        const std::size_t n = count(field, 1);
        std::string s(bytes_.substr(at_, n));
        at_ += n;
        return s;
    }
    std::vector<double> doubles(const char* field) {
        std::vector<double> v(count(field, sizeof(double)));
        for (double& d : v) d = value<double>(field);
        return v;
    }
    std::vector<Vec3> vecs(const char* field) {
        std::vector<Vec3> v(count(field, 3 * sizeof(double)));
        for (Vec3& x : v) x = vec(field);
        return v;
    }
    std::vector<Quat> quats(const char* field) {
        std::vector<Quat> v(count(field, 4 * sizeof(double)));
        for (Quat& q : v) q = quat(field);
        return v;
    }
    ContactGeometry geometry(const char* field) {
        ContactGeometry g;
        g.touching = flag(field);
        const auto scenario = value<std::uint8_t>(field);
        if (scenario >= scenario_count)
            fail(std::string("scenario code ") + std::to_string(scenario) + " in " + field);
        g.scenario = static_cast<Scenario>(scenario);
        g.overlap = value<double>(field);
        g.normal = vec(field);
        g.point = vec(field);
        return g;
    }
    WarmStart warm_start(const char* field) {
        WarmStart w;
        w.level = value<double>(field);
        // -infinity (no certificate) or finite: +infinity or NaN would certify any motion.
        if (std::isnan(w.level) || w.level == HUGE_VAL)
            fail(std::string("warm-start level ") + std::to_string(w.level) + " in " + field);
        const auto zone = [&] {
            const auto code = value<std::uint8_t>(field);
            if (code > static_cast<std::uint8_t>(SupportZone::rim))
                fail(std::string("support zone code ") + std::to_string(code) + " in " + field);
            return static_cast<SupportZone>(code);
        };
        w.zone_i = zone();
        w.zone_j = zone();
        return w;
    }
    ContactHistory history(const char* field) { return {vec(field)}; }
    ContactForce force(const char* field) {
        ContactForce f;
        f.force_on_i = vec(field);
        f.torque_on_i = vec(field);
        f.torque_on_j = vec(field);
        f.history = history(field);
        f.normal_force = value<double>(field);
        f.tangential_force = vec(field);
        f.sliding = flag(field);
        return f;
    }
    bool done() const { return at_ == bytes_.size(); }
    std::size_t offset() const { return at_; }

  private:
    std::string_view bytes_;
    const std::string& source_;
    std::size_t at_ = 0;
};

constexpr std::size_t geometry_bytes = 2 + 7 * sizeof(double);
constexpr std::size_t warm_start_bytes = sizeof(double) + 2;
constexpr std::size_t force_bytes = 16 * sizeof(double) + 1;

void write_payload(Writer& w, const Checkpoint& c) {
    const SimulationState& s = c.state;
    w.text(c.config_text);
    w.value(c.wall_time);
    w.value(s.step_count);
    w.value(s.time_step);
    w.flag(s.forces_ready);
    w.flag(s.grid_built);
    w.value(s.skin);
    w.value(s.neighbor_rebuilds);
    w.value(s.kinetic_energy);
    w.value(s.max_overlap);
    w.value(s.hold_start_step);
    w.value(s.settling_window_count);
    w.value(s.settling_window_sum);
    w.doubles(s.radius);
    w.doubles(s.length);
    w.vecs(s.position);
    w.vecs(s.velocity);
    w.vecs(s.angular_momentum);
    w.vecs(s.angular_velocity);
    w.vecs(s.force);
    w.vecs(s.torque);
    w.quats(s.orientation);
    w.doubles(s.particle_kinetic_energy);
    w.vecs(s.grid_positions_at_build);
    w.doubles(s.settling_window);
    w.value(static_cast<std::uint64_t>(s.pair_contacts.size()));
    for (const PairContact& p : s.pair_contacts) {
        w.value(p.i);
        w.value(p.j);
        w.geometry(p.geometry);
        w.warm_start(p.warm);
        w.history(p.history_before);
        w.force(p.force);
    }
    w.value(static_cast<std::uint64_t>(s.wall_contacts.size()));
    for (const WallContact& contact : s.wall_contacts) {
        w.value(contact.particle);
        w.value(contact.wall);
        w.value(contact.feature);
        w.geometry(contact.geometry);
        w.value(contact.saddle_overlap);
        w.history(contact.history_before);
        w.force(contact.force);
    }
}

Checkpoint read_payload(Reader& r) {
    Checkpoint c;
    SimulationState& s = c.state;
    c.config_text = r.text("config");
    c.wall_time = r.value<double>("wall_time");
    s.step_count = r.value<std::int64_t>("step_count");
    s.time_step = r.value<double>("time_step");
    s.forces_ready = r.flag("forces_ready");
    s.grid_built = r.flag("grid_built");
    s.skin = r.value<double>("skin");
    s.neighbor_rebuilds = r.value<std::int64_t>("neighbor_rebuilds");
    s.kinetic_energy = r.value<double>("kinetic_energy");
    s.max_overlap = r.value<double>("max_overlap");
    s.hold_start_step = r.value<std::int64_t>("hold_start_step");
    s.settling_window_count = r.value<std::int64_t>("settling_window_count");
    s.settling_window_sum = r.value<double>("settling_window_sum");
    s.radius = r.doubles("radius");
    s.length = r.doubles("length");
    s.position = r.vecs("position");
    s.velocity = r.vecs("velocity");
    s.angular_momentum = r.vecs("angular_momentum");
    s.angular_velocity = r.vecs("angular_velocity");
    s.force = r.vecs("force");
    s.torque = r.vecs("torque");
    s.orientation = r.quats("orientation");
    s.particle_kinetic_energy = r.doubles("particle_kinetic_energy");
    s.grid_positions_at_build = r.vecs("grid_positions_at_build");
    s.settling_window = r.doubles("settling_window");
    s.pair_contacts.resize(
        r.count("pair contacts", 8 + geometry_bytes + warm_start_bytes + 24 + force_bytes));
    for (PairContact& p : s.pair_contacts) {
        p.i = r.value<std::int32_t>("pair contact i");
        p.j = r.value<std::int32_t>("pair contact j");
        p.geometry = r.geometry("pair contact geometry");
        p.warm = r.warm_start("pair contact warm start");
        p.history_before = r.history("pair contact history");
        p.force = r.force("pair contact force");
    }
    s.wall_contacts.resize(r.count("wall contacts", 12 + geometry_bytes + 8 + 24 + force_bytes));
    for (WallContact& w : s.wall_contacts) {
        w.particle = r.value<std::int32_t>("wall contact particle");
        w.wall = r.value<std::int32_t>("wall contact wall");
        w.feature = r.value<std::int32_t>("wall contact feature");
        w.geometry = r.geometry("wall contact geometry");
        w.saddle_overlap = r.value<double>("wall contact saddle overlap");
        w.history_before = r.history("wall contact history");
        w.force = r.force("wall contact force");
    }
    if (!r.done())
        r.fail("payload has " + std::to_string(r.offset()) + " bytes of state but is longer");
    return c;
}

template <class T>
T read_header_value(std::string_view bytes, std::size_t offset) {
    T v;
    std::memcpy(&v, bytes.data() + offset, sizeof v);
    return v;
}

}  // namespace

std::uint64_t fnv1a_64(std::string_view bytes) {
    std::uint64_t hash = 0xcbf29ce484222325ull;
    for (char c : bytes) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 0x100000001b3ull;
    }
    return hash;
}

std::string serialize_checkpoint(const Checkpoint& checkpoint) {
    Writer payload;
    write_payload(payload, checkpoint);
    Writer file;
    file.bytes().append(checkpoint_magic);
    file.value(checkpoint_version);
    file.value(byte_order_mark);
    file.value(static_cast<std::uint64_t>(payload.bytes().size()));
    file.value(fnv1a_64(payload.bytes()));
    file.value(std::uint64_t{0});
    file.bytes() += payload.bytes();
    return std::move(file.bytes());
}

Checkpoint parse_checkpoint(std::string_view bytes, const std::string& source_name) {
    const auto refuse = [&](const std::string& what) -> CheckpointError {
        return CheckpointError(source_name + ": " + what);
    };
    if (bytes.size() < checkpoint_magic.size() ||
        bytes.substr(0, checkpoint_magic.size()) != checkpoint_magic)
        throw refuse("not a cylpack checkpoint (bad magic; expected \"" +
                     std::string(checkpoint_magic) + "\")");
    if (bytes.size() < header_size)
        throw refuse("corrupt checkpoint: truncated header (" + std::to_string(bytes.size()) +
                     " bytes, the header alone has " + std::to_string(header_size) + ")");
    const auto version = read_header_value<std::uint32_t>(bytes, 8);
    if (version == 1 || version == 2)
        throw refuse("checkpoint format version " + std::to_string(version) +
                     " is from an earlier cylpack, which kept one floor contact per particle; "
                     "this cylpack reads version " +
                     std::to_string(checkpoint_version) +
                     " only (contacts with every wall of the container): start the run again "
                     "without --resume, or resume it with the cylpack that wrote it");
    if (version != checkpoint_version)
        throw refuse("unsupported checkpoint format version " + std::to_string(version) +
                     " (this cylpack reads version " + std::to_string(checkpoint_version) + ")");
    if (read_header_value<std::uint32_t>(bytes, 12) != byte_order_mark)
        throw refuse("checkpoint written with a different byte order");
    const auto payload_size = read_header_value<std::uint64_t>(bytes, 16);
    const auto checksum = read_header_value<std::uint64_t>(bytes, 24);
    const std::size_t have = bytes.size() - header_size;
    if (payload_size != have)
        throw refuse("corrupt checkpoint: " +
                     std::string(payload_size > have ? "truncated" : "trailing bytes") +
                     " (header announces " + std::to_string(payload_size) +
                     " payload bytes, the file has " + std::to_string(have) + ")");
    const std::string_view payload = bytes.substr(header_size);
    if (fnv1a_64(payload) != checksum)
        throw refuse(
            "corrupt checkpoint: checksum mismatch (FNV-1a 64 of the payload differs "
            "from the header's)");
    Reader reader(payload, source_name);
    return read_payload(reader);
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
    // A write that fails (a full disk: ENOSPC) removes its temporary file, so that no
    // checkpoint.bin.tmp is left behind; the checkpoint under the final name keeps the last
    // good state. Durable: synced before the rename, and its directory after.
    AtomicFile file(path);
    file.write(serialize_checkpoint(checkpoint));
    file.commit(/*durable=*/true);
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CheckpointError(path.string() + ": cannot open the checkpoint");
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (in.bad()) throw CheckpointError(path.string() + ": cannot read the checkpoint");
    return parse_checkpoint(bytes.str(), path.string());
}

}  // namespace cylpack::io
