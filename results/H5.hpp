// h5: a thin RAII layer of our own over the HDF5 C API (Debian's serial libhdf5 1.10).
//
// Every handle is an Id that closes itself; every call that fails throws h5::Error with the
// operation, the object's name and HDF5's own description of the error. HDF5's automatic error
// printing is turned off (silence()): the message goes to whoever catches the Error. Only the
// results library includes this header; the core never sees HDF5.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mca::h5 {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Turns off HDF5's printing of its error stack (for the calling thread: HDF5 built thread-safe
// keeps one error stack per thread).
void silence();
// The innermost description on HDF5's error stack of this thread ("" if none).
std::string lastMessage();

class Id {
public:
    using Closer = herr_t (*)(hid_t);
    Id() = default;
    Id(hid_t id, Closer closer) : id_(id), close_(closer) {}
    Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
    Id& operator=(Id&& o) noexcept {
        if (this != &o) {
            reset();
            id_ = o.id_;
            close_ = o.close_;
            o.id_ = H5I_INVALID_HID;
        }
        return *this;
    }
    Id(const Id&) = delete;
    Id& operator=(const Id&) = delete;
    ~Id() { reset(); }
    void reset() {
        if (id_ >= 0 && close_) close_(id_);
        id_ = H5I_INVALID_HID;
    }
    // Closes now and throws if closing failed (a file's close writes its last metadata).
    void close(const std::string& what);
    hid_t get() const { return id_; }
    operator hid_t() const { return id_; }
    bool valid() const { return id_ >= 0; }

private:
    hid_t id_ = H5I_INVALID_HID;
    Closer close_ = nullptr;
};

// Throws Error("what: <HDF5's message>") when status < 0; returns status.
herr_t check(herr_t status, const std::string& what);
Id checkId(hid_t id, Id::Closer closer, const std::string& what);

// Files. create: truncates; latest library format (needed for SWMR). open: flags as H5Fopen.
Id createFile(const std::string& path);
Id openFile(const std::string& path, unsigned flags);
// Opens a file for writing whose writer was killed: clears the "open for writing" marks its
// superblock still holds (what `h5clear -s` does), which a SWMR writer leaves behind.
Id openKilledForWrite(const std::string& path);
void startSwmrWrite(const Id& file, const std::string& path);
void flush(const Id& object, const std::string& what);

Id createGroup(hid_t parent, const std::string& name); // intermediate groups created
Id openGroup(hid_t parent, const std::string& name);
Id openDataset(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& path); // every link on the path exists

// Attributes on an object.
void writeAttribute(hid_t obj, const std::string& name, const std::string& value);
void writeAttribute(hid_t obj, const std::string& name, std::int64_t value);
void writeAttribute(hid_t obj, const std::string& name, double value);
void writeAttribute(hid_t obj, const std::string& name, const std::vector<std::int64_t>& value);
void writeAttribute(hid_t obj, const std::string& name, const std::vector<std::string>& value);
bool hasAttribute(hid_t obj, const std::string& name);
std::string readStringAttribute(hid_t obj, const std::string& name);
std::int64_t readIntAttribute(hid_t obj, const std::string& name);
std::vector<std::string> readStringsAttribute(hid_t obj, const std::string& name);

// A whole string as a scalar dataset (variable length UTF-8).
void writeString(hid_t parent, const std::string& name, const std::string& value);
std::string readString(hid_t parent, const std::string& name);

// A fixed array (rank 1 of `count`, or a scalar when scalar is true) of memory type `type`,
// written whole; chunked + deflated when it is large.
void writeArray(hid_t parent, const std::string& name, hid_t type, const void* data,
                std::size_t count, bool scalar = false);
// An array's extent (rank 1 or scalar: 1) and its whole content in memory type `type`.
std::vector<hsize_t> extent(hid_t dataset);
void readAll(hid_t dataset, hid_t type, void* out);

// An extendable dataset of rows: shape [0, tail...], unlimited along the first axis, chunked one
// row per chunk when rowChunk (frames) or `chunkRows` rows at a time; shuffle + deflate(level)
// when level > 0.
Id createRows(hid_t parent, const std::string& name, hid_t fileType,
              const std::vector<hsize_t>& tail, hsize_t chunkRows, int deflateLevel);
// Appends `rows` rows at the end (memory type `type`); returns the new row count.
hsize_t appendRows(hid_t dataset, hid_t type, const void* data, hsize_t rows);
// Rows of a dataset made by createRows, and cutting it back to `rows` (a resumed run).
hsize_t rowCount(hid_t dataset);
void truncateRows(hid_t dataset, hsize_t rows);
// Row `row` (all of its tail) into `out` (memory type `type`).
void readRow(hid_t dataset, hid_t type, hsize_t row, void* out);

// A hard link `name` in parent to the object at `target` (an absolute path): H5MD shares one
// step and time dataset among the elements of a group this way.
void hardLink(hid_t parent, const std::string& target, const std::string& name);

} // namespace mca::h5
