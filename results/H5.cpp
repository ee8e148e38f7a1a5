// h5: the RAII layer over the HDF5 C API.
#include "H5.hpp"

#include <mutex>

namespace mca::h5 {

namespace {

constexpr unsigned kSwmrReadAttempts = 10;

herr_t walkInnermost(unsigned n, const H5E_error2_t* e, void* out) {
    auto* s = static_cast<std::string*>(out);
    if (n == 0 && e->desc) *s = e->desc; // the innermost error is the first one walked
    return 0;
}

std::string describe(const std::string& what) {
    const std::string m = lastMessage();
    return m.empty() ? what : what + ": " + m;
}

Id space(const std::vector<hsize_t>& dims, const std::vector<hsize_t>* maxDims = nullptr) {
    return checkId(H5Screate_simple(static_cast<int>(dims.size()), dims.data(),
                                    maxDims ? maxDims->data() : nullptr),
                   H5Sclose, "dataspace");
}

Id scalarSpace() {
    return checkId(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
}

Id stringType() {
    Id t = checkId(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
    check(H5Tset_size(t, H5T_VARIABLE), "string type");
    check(H5Tset_cset(t, H5T_CSET_UTF8), "string type");
    return t;
}

Id linkCreation() {
    Id p = checkId(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "link creation list");
    check(H5Pset_create_intermediate_group(p, 1), "link creation list");
    return p;
}

void writeAttr(hid_t obj, const std::string& name, hid_t type, const Id& sp, const void* data) {
    if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "attribute " + name);
    Id a = checkId(H5Acreate2(obj, name.c_str(), type, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                   "attribute " + name);
    check(H5Awrite(a, type, data), "attribute " + name);
}

} // namespace

void silence() {
    // No library shutdown at exit: every file is closed by its Id before then, and HDF5 1.10's
    // shutdown crashes (H5F__close_cb) on a file whose write failed (a full disk, a file-size
    // limit: tst_Limits), after the run has said so and chosen its exit code. Before the first
    // other HDF5 call, which silence() precedes everywhere.
    static const bool noAtExit = (H5dont_atexit(), true);
    (void)noAtExit;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // per thread in a thread-safe HDF5
}

std::string lastMessage() {
    std::string s;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, walkInnermost, &s);
    // The file driver's write and read errors list time, descriptor, buffer and offsets before
    // the system's reason ("... error message = 'File too large', ..."): the reason alone.
    const std::string tag = "error message = '";
    if (const auto at = s.find(tag); at != std::string::npos) {
        const auto end = s.find('\'', at + tag.size());
        const auto colon = s.find(':');
        if (end != std::string::npos && colon != std::string::npos && colon < at)
            s = s.substr(0, colon) + ": " + s.substr(at + tag.size(), end - at - tag.size());
    }
    return s;
}

void Id::close(const std::string& what) {
    if (id_ < 0) return;
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    check(close_(id), what);
}

herr_t check(herr_t status, const std::string& what) {
    if (status < 0) throw Error(describe(what));
    return status;
}

Id checkId(hid_t id, Id::Closer closer, const std::string& what) {
    if (id < 0) throw Error(describe(what));
    return Id(id, closer);
}

Id createFile(const std::string& path) {
    silence();
    Id fapl = checkId(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "library bounds");
    return checkId(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose,
                   "cannot create " + path);
}

Id openFile(const std::string& path, unsigned flags) {
    silence();
    Id fapl = checkId(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "library bounds");
    // A SWMR reader retries a metadata block whose checksum fails (a writer may be halfway
    // through it) 100 times by default, sleeping longer each time: a damaged file took more
    // than 10 s per open (found by fuzz_results). 10 attempts still ride out a torn read.
    if (flags & H5F_ACC_SWMR_READ)
        check(H5Pset_metadata_read_attempts(fapl, kSwmrReadAttempts), "metadata read attempts");
    return checkId(H5Fopen(path.c_str(), flags, fapl), H5Fclose, "cannot open " + path);
}

Id openKilledForWrite(const std::string& path) {
    silence();
    Id fapl = checkId(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "library bounds");
    hbool_t clear = 1; // HDF5's own property, as h5clear sets it
    check(H5Pset(fapl, "clear_status_flags", &clear), "clear the status flags of " + path);
    return checkId(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl), H5Fclose, "cannot open " + path);
}

void startSwmrWrite(const Id& file, const std::string& path) {
    check(H5Fstart_swmr_write(file), "single-writer/multiple-reader mode of " + path);
}

void flush(const Id& object, const std::string& what) {
    check(H5Fflush(object, H5F_SCOPE_GLOBAL), "flush " + what);
}

Id createGroup(hid_t parent, const std::string& name) {
    Id lcpl = linkCreation();
    return checkId(H5Gcreate2(parent, name.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                   "group " + name);
}

Id openGroup(hid_t parent, const std::string& name) {
    return checkId(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose, "group " + name);
}

Id openDataset(hid_t parent, const std::string& name) {
    return checkId(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "dataset " + name);
}

bool exists(hid_t parent, const std::string& path) {
    std::size_t pos = 0;
    while (pos <= path.size()) {
        const std::size_t slash = path.find('/', pos);
        const std::string prefix = path.substr(0, slash);
        if (!prefix.empty() && H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
        if (slash == std::string::npos) break;
        pos = slash + 1;
    }
    return true;
}

void writeAttribute(hid_t obj, const std::string& name, const std::string& value) {
    Id t = stringType();
    const char* p = value.c_str();
    writeAttr(obj, name, t, scalarSpace(), &p);
}

void writeAttribute(hid_t obj, const std::string& name, std::int64_t value) {
    writeAttr(obj, name, H5T_NATIVE_INT64, scalarSpace(), &value);
}

void writeAttribute(hid_t obj, const std::string& name, double value) {
    writeAttr(obj, name, H5T_NATIVE_DOUBLE, scalarSpace(), &value);
}

void writeAttribute(hid_t obj, const std::string& name, const std::vector<std::int64_t>& value) {
    writeAttr(obj, name, H5T_NATIVE_INT64, space({value.size()}), value.data());
}

void writeAttribute(hid_t obj, const std::string& name, const std::vector<std::string>& value) {
    Id t = stringType();
    std::vector<const char*> p;
    for (const auto& s : value) p.push_back(s.c_str());
    writeAttr(obj, name, t, space({value.size()}), p.data());
}

bool hasAttribute(hid_t obj, const std::string& name) {
    return H5Aexists(obj, name.c_str()) > 0;
}

std::string readStringAttribute(hid_t obj, const std::string& name) {
    Id a = checkId(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute " + name);
    Id ft = checkId(H5Aget_type(a), H5Tclose, "attribute " + name);
    if (H5Tget_class(ft) != H5T_STRING) throw Error("attribute " + name + " is not a string");
    Id t = stringType();
    char* p = nullptr;
    check(H5Aread(a, t, &p), "attribute " + name);
    std::string s = p ? p : "";
    Id sp = checkId(H5Aget_space(a), H5Sclose, "attribute " + name);
    H5Dvlen_reclaim(t, sp, H5P_DEFAULT, &p);
    return s;
}

std::int64_t readIntAttribute(hid_t obj, const std::string& name) {
    Id a = checkId(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute " + name);
    Id sp = checkId(H5Aget_space(a), H5Sclose, "attribute " + name);
    if (H5Sget_simple_extent_npoints(sp) != 1)
        throw Error("attribute " + name + " is not one value");
    std::int64_t v = 0;
    check(H5Aread(a, H5T_NATIVE_INT64, &v), "attribute " + name);
    return v;
}

std::vector<std::string> readStringsAttribute(hid_t obj, const std::string& name) {
    Id a = checkId(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute " + name);
    Id sp = checkId(H5Aget_space(a), H5Sclose, "attribute " + name);
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp));
    Id t = stringType();
    std::vector<char*> p(n, nullptr);
    check(H5Aread(a, t, p.data()), "attribute " + name);
    std::vector<std::string> out;
    for (char* s : p) out.emplace_back(s ? s : "");
    H5Dvlen_reclaim(t, sp, H5P_DEFAULT, p.data());
    return out;
}

void writeString(hid_t parent, const std::string& name, const std::string& value) {
    Id t = stringType();
    Id lcpl = linkCreation();
    Id sp = scalarSpace();
    Id d = checkId(H5Dcreate2(parent, name.c_str(), t, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT),
                   H5Dclose, "dataset " + name);
    const char* p = value.c_str();
    check(H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "dataset " + name);
}

std::string readString(hid_t parent, const std::string& name) {
    Id d = openDataset(parent, name);
    Id t = stringType();
    Id sp = checkId(H5Dget_space(d), H5Sclose, "dataset " + name);
    if (H5Sget_simple_extent_npoints(sp) != 1)
        throw Error("dataset " + name + " is not one string");
    char* p = nullptr;
    check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "dataset " + name);
    std::string s = p ? p : "";
    H5Dvlen_reclaim(t, sp, H5P_DEFAULT, &p);
    return s;
}

void writeArray(hid_t parent, const std::string& name, hid_t type, const void* data,
                std::size_t count, bool scalar) {
    Id lcpl = linkCreation();
    Id sp = scalar ? scalarSpace() : space({count});
    Id dcpl = checkId(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "dataset creation list");
    const std::size_t bytes = count * H5Tget_size(type);
    if (!scalar && bytes > 65536) {
        const hsize_t chunk = std::min<hsize_t>(count, hsize_t(1) << 18);
        check(H5Pset_chunk(dcpl, 1, &chunk), "chunks of " + name);
        check(H5Pset_shuffle(dcpl), "shuffle of " + name);
        check(H5Pset_deflate(dcpl, 1), "deflate of " + name);
    }
    Id d = checkId(H5Dcreate2(parent, name.c_str(), type, sp, lcpl, dcpl, H5P_DEFAULT), H5Dclose,
                   "dataset " + name);
    if (count > 0 || scalar)
        check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "dataset " + name);
}

std::vector<hsize_t> extent(hid_t dataset) {
    Id sp = checkId(H5Dget_space(dataset), H5Sclose, "dataspace");
    const int rank = H5Sget_simple_extent_ndims(sp);
    if (rank < 0) throw Error(describe("dataspace"));
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0) H5Sget_simple_extent_dims(sp, dims.data(), nullptr);
    return dims;
}

void readAll(hid_t dataset, hid_t type, void* out) {
    check(H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), "read");
}

Id createRows(hid_t parent, const std::string& name, hid_t fileType,
              const std::vector<hsize_t>& tail, hsize_t chunkRows, int deflateLevel) {
    std::vector<hsize_t> dims{0}, maxDims{H5S_UNLIMITED}, chunk{chunkRows};
    for (hsize_t t : tail) {
        dims.push_back(t);
        maxDims.push_back(t);
        chunk.push_back(std::max<hsize_t>(t, 1));
    }
    Id sp = space(dims, &maxDims);
    Id dcpl = checkId(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "dataset creation list");
    check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "chunks of " + name);
    if (deflateLevel > 0) {
        check(H5Pset_shuffle(dcpl), "shuffle of " + name);
        check(H5Pset_deflate(dcpl, static_cast<unsigned>(deflateLevel)), "deflate of " + name);
    }
    Id lcpl = linkCreation();
    return checkId(H5Dcreate2(parent, name.c_str(), fileType, sp, lcpl, dcpl, H5P_DEFAULT),
                   H5Dclose, "dataset " + name);
}

hsize_t appendRows(hid_t dataset, hid_t type, const void* data, hsize_t rows) {
    std::vector<hsize_t> dims = extent(dataset);
    const hsize_t start = dims[0];
    dims[0] += rows;
    check(H5Dset_extent(dataset, dims.data()), "extend");
    Id fs = checkId(H5Dget_space(dataset), H5Sclose, "dataspace");
    std::vector<hsize_t> offset(dims.size(), 0), count = dims;
    offset[0] = start;
    count[0] = rows;
    check(H5Sselect_hyperslab(fs, H5S_SELECT_SET, offset.data(), nullptr, count.data(), nullptr),
          "select rows");
    Id ms = space(count);
    check(H5Dwrite(dataset, type, ms, fs, H5P_DEFAULT, data), "write rows");
    return dims[0];
}

hsize_t rowCount(hid_t dataset) {
    const std::vector<hsize_t> dims = extent(dataset);
    return dims.empty() ? 1 : dims[0];
}

void truncateRows(hid_t dataset, hsize_t rows) {
    std::vector<hsize_t> dims = extent(dataset);
    if (dims.empty() || dims[0] <= rows) return;
    dims[0] = rows;
    check(H5Dset_extent(dataset, dims.data()), "truncate");
}

void readRow(hid_t dataset, hid_t type, hsize_t row, void* out) {
    const std::vector<hsize_t> dims = extent(dataset);
    if (dims.empty() || row >= dims[0]) throw Error("row " + std::to_string(row) + " out of range");
    Id fs = checkId(H5Dget_space(dataset), H5Sclose, "dataspace");
    std::vector<hsize_t> offset(dims.size(), 0), count = dims;
    offset[0] = row;
    count[0] = 1;
    check(H5Sselect_hyperslab(fs, H5S_SELECT_SET, offset.data(), nullptr, count.data(), nullptr),
          "select row");
    Id ms = space(count);
    check(H5Dread(dataset, type, ms, fs, H5P_DEFAULT, out), "read row");
}

void hardLink(hid_t parent, const std::string& target, const std::string& name) {
    check(H5Lcreate_hard(parent, target.c_str(), parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
          "link " + name);
}

} // namespace mca::h5
