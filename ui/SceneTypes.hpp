// SceneTypes: what the GUI knows about each scene type, in one table (the one place a new scene
// type or a new editable field is added on the GUI side).
//
// For each type: a default document (one of resources/scenes/, embedded), the fields its scene
// panel edits (dotted JSON path, label, display unit, kind) and the live plots drawn from its time
// series columns (SeriesSampler). The widgets are built from these tables, so a new scene family
// (the 2D compression specimen, the plate and rod) plugs in as rows here, without new widgets.
//
// Units: the document always holds SI (the scene format's rule). A field is shown in its display
// unit: shown = SI * perSi (mm: perSi = 1e3). Converting back divides by perSi, which is exact for
// decimal input such as 0.5 mm -> 5e-4 m.
#pragma once

#include <nlohmann/json.hpp>

#include <QList>

#include <QString>
#include <QStringList>
#include <map>
#include <string>

namespace mca::ui {

using Json = nlohmann::ordered_json;

struct FieldSpec {
    enum class Kind {
        Number,   // free text read as a number; anything else is kept as text (and reported)
        Integer,  // the same, for an integer field
        Choice,   // one of `choices` (JSON strings)
        Boolean,  // true or false
        Material, // a material name: a preset or a key of the scene's "materials"
        Text      // free text (the scene's name and description)
    };
    QString path;  // "chain.driven_velocity"
    QString label; // "Driven velocity"
    Kind kind = Kind::Number;
    QString unit; // display unit, "" when dimensionless
    double perSi = 1.0;
    QStringList choices{}; // empty: the core's schema table gives them (SceneKind.hpp)
    QString help{};        // tooltip: what the field means; empty: the core's schema table's
    // Set on the rows expandFields() makes for one item of a list (a plate): the item's index.
    int item = -1;
};

// A list of like bodies (the penetration scene's plates) edited item by item: the form shows a
// titled group of `fields` per item of the array at `arrayPath` (paths relative to the item), with
// buttons to add and remove items. A field named in `notOnFirst` is not shown for item 0 (a first
// plate's gap means nothing).
struct ListSpec {
    QString arrayPath; // "penetration.plates"; empty: the scene type has no list
    QString itemTitle; // "Plate %1" (numbered from 1)
    QString addLabel;  // "Add plate"
    QList<FieldSpec> fields;
    QStringList notOnFirst;
    int minItems = 1, maxItems = 20;
    double newItemGap = 0.005; // m, the gap of an added item below the last one
};

struct PlotSpec {
    QString title;
    QString xColumn; // a SeriesSampler column
    QStringList yColumns;
    QString xLabel, yLabel; // axis titles with their display units in parentheses
    double xPerSi = 1.0, yPerSi = 1.0;
    QStringList yNames{}; // the curves' names in the legend, one per y column
};

struct SceneTypeUi {
    QString type;            // the scene file's "type"
    QString title;           // for menus
    QString defaultScene;    // file name of its default document in resources/scenes/ (embedded)
    QList<FieldSpec> fields; // the fields outside the list
    ListSpec list;           // shown before `fields`
    QList<PlotSpec> plots;

    // Every editable field of `doc` in form order: the list's fields for each of its items (with
    // concrete paths, "penetration.plates.1.thickness", and `item` set), then `fields`.
    QList<FieldSpec> expandFields(const Json& doc) const;
    // The number of items of the list in `doc` (0 when the type has no list or doc none).
    int listCount(const Json& doc) const;

    // The default document, read from the example scene embedded in the program.
    Json defaultDocument() const;
};

// resources/scenes/*.json by file name, embedded at build time (EmbeddedScenes.cpp.in).
const std::map<std::string, std::string>& embeddedScenes();

// The first entry is the scene a new window starts with.
const QList<SceneTypeUi>& sceneTypes();
// The entry of a type; the first (default) entry when the type is unknown.
const SceneTypeUi& sceneTypeUi(const QString& type);

// The material fields of the material editor (the same for every scene type), relative to
// "materials.<name>.".
const QList<FieldSpec>& materialFieldSpecs();

// Text <-> JSON value of a field, in its display unit: "0.5" (mm) -> 5e-4; "abc" -> "abc" (kept,
// so the scene's own validation names it); "" -> null (the field is removed: default or missing).
Json parseFieldText(const FieldSpec& spec, const QString& text);

// SceneIO's message about a field, in the field's display unit: for a field shown in mm,
// "penetration.plates.0.thickness = -0.005: out of range; allowed 1e-06 <= thickness <= 10 m"
// reads "Thickness = -5 mm: out of range; allowed 0.001 <= thickness <= 10000 mm
// (penetration.plates.0.thickness)". A field shown in SI units keeps the message as it is.
QString displayMessage(const FieldSpec& spec, const QString& message);
QString fieldText(const FieldSpec& spec, const Json& value);

} // namespace mca::ui
