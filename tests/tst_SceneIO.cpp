// tst_SceneIO: scene files in and out (core/src/SceneIO.cpp, core/src/MaterialLibrary.cpp).
//
// Covers: every malformed file of tests/data/bad-scenes/ against the message fragment that
// expected.txt gives for it; the shipped scenes; the documented defaults; the presets against
// resources/materials.json (read with Qt's own JSON parser, so the check does not trust the code
// under test); the material override rule; "--set" overrides; the sceneToJson round trip; comment
// keys; and that docs/scene-format.md has a table row for every key the parser accepts.
#include "mca/SceneIO.hpp"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QSet>
#include <QStringList>
#include <QTest>

#include <functional>
#include <string>
#include <vector>

using namespace mca;

namespace {

const QString kSourceDir = QStringLiteral(MCA_SOURCE_DIR);
const QString kBadScenes = QStringLiteral(MCA_TEST_DATA_DIR) + QStringLiteral("/bad-scenes");

// The smallest valid scene: every optional field left to its default.
const std::string kMinimal = R"({
  "schema_version": 1,
  "type": "chain",
  "chain": { "automata": 10, "material": "steel", "driven_velocity": 50 },
  "solver": { "end_time": 1e-5 }
})";

QString readText(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return {};
    return QString::fromUtf8(f.readAll());
}

// The SceneError message thrown by `f`, or "" when it does not throw; `path` gets path().
QString errorOf(const std::function<void()>& f, QString* path = nullptr) {
    try {
        f();
    } catch (const SceneError& e) {
        if (path) *path = QString::fromStdString(e.path());
        return QString::fromStdString(e.what());
    }
    return {};
}

QString parseError(const std::string& text, const std::vector<std::string>& overrides = {},
                   QString* path = nullptr) {
    return errorOf([&] { parseScene(text, "<string>", overrides); }, path);
}

// First field that differs between two scenes, "" when they are equal. Doubles are compared
// exactly: the round trip must not lose a bit.
QString difference(const SceneDesc& a, const SceneDesc& b) {
#define MCA_SAME(field)                                                                            \
    if (!(a.field == b.field)) return QStringLiteral(#field);
    MCA_SAME(schemaVersion)
    MCA_SAME(name)
    MCA_SAME(description)
    MCA_SAME(type)
    MCA_SAME(materials.size())
    for (const auto& [key, ma] : a.materials) {
        const auto it = b.materials.find(key);
        if (it == b.materials.end()) return QStringLiteral("materials.") + key.c_str();
        const MaterialDesc& mb = it->second;
        const QString where = QStringLiteral("materials.") + key.c_str() + ".";
        if (ma.name != mb.name) return where + "name";
        if (ma.preset != mb.preset) return where + "preset";
        if (ma.description != mb.description) return where + "description";
        if (ma.density != mb.density) return where + "density";
        if (ma.c0 != mb.c0) return where + "c0";
        if (ma.b != mb.b) return where + "b";
        if (ma.shearModulus != mb.shearModulus) return where + "shearModulus";
        if (ma.yieldStress != mb.yieldStress) return where + "yieldStress";
    }
    MCA_SAME(chain.automata)
    MCA_SAME(chain.material)
    MCA_SAME(chain.drivenVelocity)
    MCA_SAME(chain.crossSection)
    MCA_SAME(chain.rightEnd)
    MCA_SAME(solver.automatonSize)
    MCA_SAME(solver.timeStepFactor)
    MCA_SAME(solver.endTime)
    MCA_SAME(solver.response)
    MCA_SAME(solver.viscosity.quadratic)
    MCA_SAME(solver.viscosity.linear)
    MCA_SAME(solver.timeStepUpdateInterval)
    MCA_SAME(solver.cappedTangentRatio)
    MCA_SAME(solver.maxStepsGuard)
    MCA_SAME(output.historyInterval)
    MCA_SAME(output.profileTimes)
#undef MCA_SAME
    return {};
}

void checkRoundTrip(const SceneDesc& scene) {
    const std::string json = sceneToJson(scene);
    SceneDesc again;
    const QString err = errorOf([&] { again = parseScene(json, "<round trip>"); });
    QVERIFY2(err.isEmpty(), qPrintable(err + "\n" + QString::fromStdString(json)));
    const QString diff = difference(scene, again);
    QVERIFY2(diff.isEmpty(), qPrintable("differs after the round trip: " + diff));
    QCOMPARE(QString::fromStdString(sceneToJson(again)), QString::fromStdString(json));
}

// Every key the parser accepts, per object, as docs/scene-format.md must list them.
struct ObjectKeys {
    const char* path; // where tst injects an unknown key ("" is the top level)
    QStringList keys;
};
const std::vector<ObjectKeys> kAcceptedKeys = {
    {"",
     {"schema_version", "type", "name", "description", "materials", "chain", "solver", "output"}},
    {"materials.steel",
     {"preset", "description", "density", "c0", "b", "shear_modulus", "yield_stress"}},
    {"chain", {"automata", "material", "driven_velocity", "cross_section", "right_end"}},
    {"solver",
     {"automaton_size", "time_step_factor", "end_time", "response", "viscosity",
      "time_step_update_interval", "capped_tangent_ratio", "max_steps"}},
    {"solver.viscosity", {"quadratic", "linear"}},
    {"output", {"history_interval", "profile_times"}},
};

} // namespace

class tst_SceneIO : public QObject {
    Q_OBJECT

private slots:
    void badScenes_data();
    void badScenes();
    void badScenesAllListed();
    void messageShapes();
    void errorPaths();
    void malformedJsonPosition();
    void unreadableFiles();
    void shippedScenes();
    void minimalSceneDefaults();
    void presetsMatchResourceFile();
    void materialOverrideKeepsPreset();
    void implicitPreset();
    void chainMaterialAddsPreset();
    void integerFields();
    void overrides();
    void badOverrides();
    void roundTrip();
    void commentKeysIgnored();
    void docListsEveryKey();
    void enumNames();
};

void tst_SceneIO::badScenes_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("expected");
    const QString text = readText(kBadScenes + "/expected.txt");
    QVERIFY2(!text.isEmpty(), "cannot read bad-scenes/expected.txt");
    for (const QString& line : text.split('\n', Qt::SkipEmptyParts)) {
        const QStringList parts = line.split('\t');
        QVERIFY2(parts.size() == 2, qPrintable("expected.txt: not FILE<TAB>substring: " + line));
        QTest::newRow(qPrintable(parts[0])) << parts[0] << parts[1];
    }
}

void tst_SceneIO::badScenes() {
    QFETCH(QString, file);
    QFETCH(QString, expected);
    const std::string path = (kBadScenes + "/" + file).toStdString();
    const QString message = errorOf([&] { loadScene(path); });
    QVERIFY2(!message.isEmpty(), "loadScene did not throw SceneError");
    QVERIFY2(message.startsWith(QString::fromStdString(path) + ": "),
             qPrintable("the message does not start with the file name: " + message));
    QVERIFY2(message.contains(expected), qPrintable("message: " + message));
}

void tst_SceneIO::badScenesAllListed() {
    QSet<QString> listed;
    for (const QString& line :
         readText(kBadScenes + "/expected.txt").split('\n', Qt::SkipEmptyParts))
        listed.insert(line.section('\t', 0, 0));
    const QStringList files = QDir(kBadScenes).entryList({"*.json"}, QDir::Files);
    QCOMPARE(QSet<QString>(files.begin(), files.end()), listed);
    QVERIFY(files.size() >= 12);
    QCOMPARE(QFileInfo(kBadScenes + "/empty.json").size(), 0);
}

void tst_SceneIO::messageShapes() {
    QCOMPARE(parseError(kMinimal, {"materials.steel.b=-1"}),
             QString("<string>: materials.steel.b = -1: out of range; allowed 0 <= b <= 10"));
    QCOMPARE(parseError(kMinimal, {"materials.steel.density=0.5"}),
             QString("<string>: materials.steel.density = 0.5: out of range; allowed 1 <= "
                     "density <= 100000 kg/m^3"));
    QCOMPARE(parseError(kMinimal, {"materials.steel.shear_modulus=3e12"}),
             QString("<string>: materials.steel.shear_modulus = 3e12: out of range; allowed 0 <= "
                     "shear_modulus <= 2e12 Pa"));
    QCOMPARE(parseError(kMinimal, {"solver.automaton_size=1e-10"}),
             QString("<string>: solver.automaton_size = 1e-10: out of range; allowed 1e-9 <= "
                     "automaton_size <= 10 m"));
    QCOMPARE(parseError(kMinimal, {"chain.cross_section=0"}),
             QString("<string>: chain.cross_section = 0: out of range; allowed 0 < cross_section "
                     "<= 1000000 m^2"));
    QCOMPARE(parseError(kMinimal, {"chain.automata=many"}),
             QString("<string>: chain.automata = \"many\": wrong type (string); expected an "
                     "integer"));
    QCOMPARE(parseError(kMinimal, {"chain.driven_velocity=\"100\""}),
             QString("<string>: chain.driven_velocity = \"100\": wrong type (string); expected a "
                     "number"));
    QCOMPARE(parseError(kMinimal, {"solver.end_time=null"}),
             QString("<string>: solver.end_time = null: wrong type (null); expected a number"));
    QCOMPARE(parseError(kMinimal, {"chain.colour=red"}),
             QString("<string>: chain.colour: unknown key; allowed keys: automata, material, "
                     "driven_velocity, cross_section, right_end"));
    QCOMPARE(parseError(kMinimal, {"solver.response=cubic"}),
             QString("<string>: solver.response = \"cubic\": not allowed; allowed values: "
                     "\"linear\", \"shock_adiabat\""));
    QCOMPARE(parseError(kMinimal, {"chain.material=unobtanium"}),
             QString("<string>: chain.material = \"unobtanium\": unknown material; allowed: a key "
                     "of \"materials\" or a preset (steel, steel-4340, tungsten-heavy-alloy)"));
    QCOMPARE(parseError(""), QString("<string>: the file is empty; a scene is a JSON object with "
                                     "\"schema_version\" and \"type\""));
    QCOMPARE(parseError(" \n\t\n"), parseError(""));
    QCOMPARE(parseError("\"a string\""), QString("<string>: the document is not a JSON object"));
    QCOMPARE(parseError(R"({"schema_version": 1, "type": "chain",
                            "chain": {"automata": 10, "material": "steel"},
                            "solver": {"end_time": 1e-5}})"),
             QString("<string>: chain.driven_velocity: required field is missing (a number, "
                     "-10000 <= driven_velocity <= 10000 m/s)"));
    // A long value is cut to 60 characters.
    const QString longName(200, 'x');
    const QString message =
        parseError(kMinimal, {"chain.automata=\"" + longName.toStdString() + "\""});
    QVERIFY2(message.contains("chain.automata = \"" + QString(56, 'x') + "...: wrong type"),
             qPrintable(message));
}

void tst_SceneIO::errorPaths() {
    QString path;
    parseError(kMinimal, {"materials.steel.b=-1"}, &path);
    QCOMPARE(path, QString("materials.steel.b"));
    parseError(kMinimal, {"output.profile_times=[0, 2e3]"}, &path);
    QCOMPARE(path, QString("output.profile_times.1"));
    parseError(kMinimal, {"solver.viscosity.cubic=1"}, &path);
    QCOMPARE(path, QString("solver.viscosity.cubic"));
    parseError(R"({"schema_version": 1, "type": "chain", "solver": {"end_time": 1}})", {}, &path);
    QCOMPARE(path, QString("chain"));
    parseError("{\n  \"a\": 1\n  \"b\": 2\n}", {}, &path);
    QCOMPARE(path, QString(""));
    // Duplicate keys inside arrays of objects are found too, with their index.
    const QString dup = parseError(R"({"x": [{}, {"k": 1, "k": 2}]})", {}, &path);
    QCOMPARE(path, QString("x.1.k"));
    QVERIFY2(dup.contains("x.1.k: duplicate key"), qPrintable(dup));
    // schema_version comes first, even before an unknown key.
    QVERIFY(parseError(R"({"colour": 1, "schema_version": 2})").contains("schema_version = 2"));
    QVERIFY(parseError(R"({"type": "chain"})").contains("schema_version: required field"));
    QVERIFY(parseError(R"({"schema_version": 1, "type": "grid"})")
                .contains("type = \"grid\": not allowed; allowed values: \"chain\""));
}

void tst_SceneIO::malformedJsonPosition() {
    const QString m = parseError("{\n  \"a\": 1\n  \"b\": 2\n}");
    QVERIFY2(m.startsWith("<string>: line 3, column 5: malformed JSON: "), qPrintable(m));
    QVERIFY2(m.contains("comma"), qPrintable(m));
    const QString eof = parseError("{\"schema_version\": 1,");
    QVERIFY2(eof.startsWith("<string>: line 1, column 22: malformed JSON: "), qPrintable(eof));
    QVERIFY2(eof.contains("end of input"), qPrintable(eof));
    const QString overflow = parseError("{\n\"a\": -1e999}");
    QVERIFY2(overflow.startsWith("<string>: line 2, column "), qPrintable(overflow));
    QVERIFY2(overflow.contains("malformed JSON: number overflow"), qPrintable(overflow));
}

void tst_SceneIO::unreadableFiles() {
    const std::string missing = (kBadScenes + "/no-such-file.json").toStdString();
    QCOMPARE(errorOf([&] { loadScene(missing); }),
             QString::fromStdString(missing) + ": cannot read the file: No such file or directory");
    const std::string dir = kBadScenes.toStdString();
    QCOMPARE(errorOf([&] { loadScene(dir); }),
             QString::fromStdString(dir) + ": cannot read the file: Is a directory");
}

void tst_SceneIO::shippedScenes() {
    const std::string dir = (kSourceDir + "/resources/scenes/").toStdString();
    const SceneDesc lin = loadScene(dir + "chain-linear.json");
    QCOMPARE(lin.name, std::string("chain-linear"));
    QVERIFY(!lin.description.empty());
    QCOMPARE(lin.chain.automata, 100);
    QCOMPARE(lin.chain.material, std::string("steel"));
    QCOMPARE(lin.chain.drivenVelocity, 100.0);
    QVERIFY(lin.chain.rightEnd == ChainDesc::RightEnd::Fixed);
    QCOMPARE(lin.solver.automatonSize, 0.5e-3);
    QCOMPARE(lin.solver.endTime, 1.2e-4);
    QVERIFY(lin.solver.response == ResponseLaw::Linear);
    QCOMPARE(lin.material("steel").density, 7850.0);
    QCOMPARE(lin.material("steel").preset, std::string("steel"));

    const SceneDesc hug = loadScene(dir + "chain-hugoniot.json");
    QCOMPARE(hug.name, std::string("chain-hugoniot"));
    QVERIFY(!hug.description.empty());
    QCOMPARE(hug.chain.automata, 200);
    QCOMPARE(hug.chain.drivenVelocity, 500.0);
    QCOMPARE(hug.solver.automatonSize, 0.5e-3);
    QCOMPARE(hug.solver.endTime, 1.0e-4);
    QVERIFY(hug.solver.response == ResponseLaw::ShockAdiabat);
    QCOMPARE(hug.output.profileTimes, (std::vector<double>{5e-6, 1e-5, 1.5e-5}));
    QCOMPARE(hug.material("steel").preset, std::string("steel"));
    QCOMPARE(hug.material("steel").b, 1.49);
}

void tst_SceneIO::minimalSceneDefaults() {
    const SceneDesc s = parseScene(kMinimal, "<string>");
    // The numbers of docs/scene-format.md, written out rather than taken from the structs.
    QCOMPARE(s.schemaVersion, 1);
    QVERIFY(s.type == SceneType::Chain);
    QCOMPARE(s.name, std::string());
    QCOMPARE(s.description, std::string());
    QCOMPARE(s.chain.automata, 10);
    QCOMPARE(s.chain.drivenVelocity, 50.0);
    QCOMPARE(s.chain.crossSection, 1.0);
    QVERIFY(s.chain.rightEnd == ChainDesc::RightEnd::Fixed);
    QCOMPARE(s.solver.automatonSize, 5e-4);
    QCOMPARE(s.solver.timeStepFactor, 0.3);
    QCOMPARE(s.solver.endTime, 1e-5);
    QVERIFY(s.solver.response == ResponseLaw::ShockAdiabat);
    QCOMPARE(s.solver.viscosity.quadratic, 1.5);
    QCOMPARE(s.solver.viscosity.linear, 0.06);
    QCOMPARE(s.solver.timeStepUpdateInterval, 10);
    QCOMPARE(s.solver.cappedTangentRatio, 30.0);
    QCOMPARE(s.solver.maxStepsGuard, 5e8);
    QCOMPARE(s.output.historyInterval, 0.0);
    QVERIFY(s.output.profileTimes.empty());
    QCOMPARE(s.materials.size(), std::size_t(1)); // the preset named by chain.material
}

void tst_SceneIO::presetsMatchResourceFile() {
    const QString text = readText(kSourceDir + "/resources/materials.json");
    const QJsonObject file =
        QJsonDocument::fromJson(text.toUtf8()).object()["materials"].toObject();
    QVERIFY(!file.isEmpty());
    const auto& presets = materialPresets();
    QCOMPARE(presets.size(), std::size_t(file.size()));
    for (auto it = file.begin(); it != file.end(); ++it) {
        const QJsonObject f = it->toObject();
        const auto p = presets.find(it.key().toStdString());
        QVERIFY2(p != presets.end(), qPrintable(it.key()));
        const MaterialDesc& m = p->second;
        QCOMPARE(m.name, it.key().toStdString());
        QCOMPARE(m.preset, it.key().toStdString());
        QCOMPARE(m.density, f["density"].toDouble());
        QCOMPARE(m.c0, f["c0"].toDouble());
        QCOMPARE(m.b, f["b"].toDouble());
        QCOMPARE(m.shearModulus, f["shear_modulus"].toDouble());
        QCOMPARE(m.yieldStress, f["yield_stress"].toDouble());
        QCOMPARE(m.description, f["description"].toString().toStdString());
    }
    // Spot values, in case both readers were wrong the same way.
    QCOMPARE(presets.at("steel").c0, 4570.0);
    QCOMPARE(presets.at("tungsten-heavy-alloy").density, 17600.0);
    QCOMPARE(&materialPresets(), &presets); // parsed once
    // Each preset, unchanged, passes the scene ranges (sceneToJson writes its numbers out).
    for (const auto& [name, m] : presets)
        checkRoundTrip(parseScene(kMinimal, "<string>", {"chain.material=" + name}));
}

void tst_SceneIO::materialOverrideKeepsPreset() {
    const SceneDesc s = parseScene(kMinimal, "<string>",
                                   {"materials.armour.preset=steel-4340",
                                    "materials.armour.density=8000", "chain.material=armour"});
    const MaterialDesc& m = s.material("armour");
    const MaterialDesc& p = materialPresets().at("steel-4340");
    QCOMPARE(m.name, std::string("armour"));
    QCOMPARE(m.preset, std::string("steel-4340"));
    QCOMPARE(m.density, 8000.0);
    QCOMPARE(m.c0, p.c0);
    QCOMPARE(m.b, p.b);
    QCOMPARE(m.shearModulus, p.shearModulus);
    QCOMPARE(m.yieldStress, p.yieldStress);
    QCOMPARE(m.description, p.description);
    QCOMPARE(s.materials.count("steel"), std::size_t(0)); // only what the scene uses or names

    // A description given replaces the preset's.
    const SceneDesc d = parseScene(kMinimal, "<string>", {"materials.steel.description=mine"});
    QCOMPARE(d.material("steel").description, std::string("mine"));
}

void tst_SceneIO::implicitPreset() {
    // A key that names a preset inherits it without "preset" ...
    const SceneDesc s = parseScene(kMinimal, "<string>", {"materials.steel.density=8000"});
    const MaterialDesc& m = s.material("steel");
    QCOMPARE(m.preset, std::string("steel"));
    QCOMPARE(m.density, 8000.0);
    QCOMPARE(m.c0, materialPresets().at("steel").c0);
    // ... which is what lets --set change a shipped scene that only names "steel".
    const std::string lin = (kSourceDir + "/resources/scenes/chain-linear.json").toStdString();
    QCOMPARE(loadScene(lin, {"materials.steel.density=8000"}).material("steel").density, 8000.0);
    // "preset" wins over the key.
    const SceneDesc t = parseScene(kMinimal, "<string>", {"materials.steel.preset=steel-4340"});
    QCOMPARE(t.material("steel").preset, std::string("steel-4340"));
    QCOMPARE(t.material("steel").density, 7810.0);
    // A key that names no preset needs all five numbers.
    QString path;
    const QString err = parseError(kMinimal, {"materials.al.density=2700"}, &path);
    QCOMPARE(path, QString("materials.al.c0"));
    QVERIFY2(err.contains("required field is missing") && err.contains("\"preset\""),
             qPrintable(err));
    const SceneDesc full =
        parseScene(kMinimal, "<string>",
                   {R"(materials.al={"density": 2700, "c0": 5350, "b": 1.34, "shear_modulus": 26e9,
             "yield_stress": 3e8})",
                    "chain.material=al"});
    QCOMPARE(full.material("al").preset, std::string());
    QCOMPARE(full.material("al").c0, 5350.0);
}

void tst_SceneIO::chainMaterialAddsPreset() {
    const SceneDesc s = parseScene(kMinimal, "<string>", {"chain.material=tungsten-heavy-alloy"});
    QCOMPARE(s.materials.size(), std::size_t(1));
    const MaterialDesc& m = s.material("tungsten-heavy-alloy");
    QCOMPARE(m.name, std::string("tungsten-heavy-alloy"));
    QCOMPARE(m.preset, std::string("tungsten-heavy-alloy"));
    QCOMPARE(m.density, 17600.0);
    // A scene material of the same name wins over the preset.
    const SceneDesc t = parseScene(kMinimal, "<string>", {"materials.steel.b=2"});
    QCOMPARE(t.material("steel").b, 2.0);
}

void tst_SceneIO::integerFields() {
    QCOMPARE(parseScene(kMinimal, "<string>", {"chain.automata=100.0"}).chain.automata, 100);
    QCOMPARE(parseScene(kMinimal, "<string>", {"chain.automata=1e7"}).chain.automata, 10000000);
    QVERIFY(parseError(kMinimal, {"chain.automata=2.5"}).contains("must be an integer"));
    QVERIFY(parseError(kMinimal, {"chain.automata=1e8"}).contains("out of range"));
    QVERIFY(parseError(kMinimal, {"chain.automata=true"}).contains("wrong type (boolean)"));
    QVERIFY(parseError(kMinimal, {"solver.time_step_update_interval=0"})
                .contains("allowed 1 <= time_step_update_interval <= 1000000"));
    QCOMPARE(parseScene(kMinimal, "<string>", {"schema_version=1.0"}).schemaVersion, 1);
}

void tst_SceneIO::overrides() {
    const auto with = [](std::vector<std::string> o) {
        return parseScene(kMinimal, "<string>", o);
    };
    QCOMPARE(with({"chain.automata=400"}).chain.automata, 400);                       // number
    QCOMPARE(with({"chain.automata=400", "chain.automata=401"}).chain.automata, 401); // in order
    QCOMPARE(with({"chain.material=steel-4340"}).chain.material, std::string("steel-4340"));
    QCOMPARE(with({"name=\"123\""}).name, std::string("123"));   // quoted JSON string
    QCOMPARE(with({"name=a=b"}).name, std::string("a=b"));       // first '=' splits
    QCOMPARE(with({"description="}).description, std::string()); // empty string
    QVERIFY(with({"chain.right_end=free"}).chain.rightEnd == ChainDesc::RightEnd::Free);
    QCOMPARE(with({"output.profile_times=[1e-6, 2e-6]"}).output.profileTimes,
             (std::vector<double>{1e-6, 2e-6})); // array; also creates "output"
    QCOMPARE(with({"output.profile_times=[1e-6, 2e-6]", "output.profile_times.1=3e-6"})
                 .output.profileTimes,
             (std::vector<double>{1e-6, 3e-6}));                    // array index
    const SceneDesc nested = with({"solver.viscosity.linear=0.1"}); // creates "viscosity"
    QCOMPARE(nested.solver.viscosity.linear, 0.1);
    QCOMPARE(nested.solver.viscosity.quadratic, 1.5);
    QCOMPARE(with({"solver.viscosity={\"quadratic\": 2}"}).solver.viscosity.quadratic, 2.0);
    // Bad values give the normal messages.
    QVERIFY(
        parseError(kMinimal, {"chain.automata=1"}).contains("chain.automata = 1: out of range"));
    QVERIFY(parseError(kMinimal, {"solver.viscosity.cubic=1"})
                .contains("solver.viscosity.cubic: unknown key; allowed keys: quadratic, linear"));
}

void tst_SceneIO::badOverrides() {
    QString path;
    QString m = parseError(kMinimal, {"=5"}, &path);
    QVERIFY2(m.contains("override \"=5\"") && m.contains("path"), qPrintable(m));
    QCOMPARE(path, QString());
    m = parseError(kMinimal, {"chain.automata"});
    QVERIFY2(m.contains("override \"chain.automata\": expected path=value"), qPrintable(m));
    m = parseError(kMinimal, {"chain..automata=3"});
    QVERIFY2(m.contains("empty segment"), qPrintable(m));
    m = parseError(kMinimal, {"output.profile_times=[1e-6]", "output.profile_times.1=2e-6"}, &path);
    QCOMPARE(path, QString("output.profile_times.1"));
    QVERIFY2(m.contains("output.profile_times.1: index out of range"), qPrintable(m));
    m = parseError(kMinimal, {"output.profile_times=[1e-6]", "output.profile_times.x=2e-6"}, &path);
    QCOMPARE(path, QString("output.profile_times.x"));
    m = parseError(kMinimal, {"chain.automata.x=3"}, &path);
    QCOMPARE(path, QString("chain.automata"));
    QVERIFY2(m.contains("chain.automata is a number"), qPrintable(m));
    m = parseError(kMinimal, {"output.profile_times=[1]", "output.profile_times.99999999999=1"});
    QVERIFY2(m.contains("index out of range"), qPrintable(m));
}

void tst_SceneIO::roundTrip() {
    const std::string dir = (kSourceDir + "/resources/scenes/").toStdString();
    checkRoundTrip(loadScene(dir + "chain-linear.json"));
    checkRoundTrip(loadScene(dir + "chain-hugoniot.json"));
    checkRoundTrip(parseScene(kMinimal, "<string>"));
    // Every field away from its default, every preset (so their values must pass the scene
    // ranges), a fully specified material and awkward doubles.
    const SceneDesc rich = parseScene(kMinimal, "<string>",
                                      {"name=rich \"quoted\" ünïcode",
                                       "description=line one\nline two",
                                       "materials.steel.density=7900.123456789012",
                                       "materials.steel-4340={}",
                                       "materials.wha.preset=tungsten-heavy-alloy",
                                       "materials.wha.b=1.1",
                                       "materials.wha.description=a description of its own",
                                       R"(materials.al={"density": 2700, "c0": 5350, "b": 0,
                                          "shear_modulus": 0, "yield_stress": 1e-300,
                                          "description": "no preset"})",
                                       "chain.material=al",
                                       "chain.automata=12345",
                                       "chain.driven_velocity=-0.1",
                                       "chain.cross_section=1e-12",
                                       "chain.right_end=free",
                                       "solver.automaton_size=1e-9",
                                       "solver.time_step_factor=0.1",
                                       "solver.end_time=0.30000000000000004",
                                       "solver.response=linear",
                                       "solver.viscosity.quadratic=0",
                                       "solver.viscosity.linear=10",
                                       "solver.time_step_update_interval=1",
                                       "solver.capped_tangent_ratio=2",
                                       "solver.max_steps=1e12",
                                       "output.history_interval=1e-7",
                                       "output.profile_times=[0, 1e-6, 1000]"});
    QCOMPARE(rich.materials.size(), std::size_t(4));
    checkRoundTrip(rich);
    // Written out fully: defaults and every material's numbers.
    const QString json = QString::fromStdString(sceneToJson(parseScene(kMinimal, "<string>")));
    for (const char* key : {"\"max_steps\"", "\"viscosity\"", "\"profile_times\"",
                            "\"shear_modulus\"", "\"preset\": \"steel\"", "\"right_end\""})
        QVERIFY2(json.contains(key), key);
    QVERIFY(json.contains("\n  \"type\": \"chain\"")); // 2-space indent
}

void tst_SceneIO::commentKeysIgnored() {
    const std::string text = R"({
      "_comment": "top",
      "schema_version": 1,
      "type": "chain",
      "materials": { "_note": "not a material", "steel": { "_why": 1, "b": 1.5 } },
      "chain": { "automata": 10, "material": "steel", "driven_velocity": 50, "_x": [1] },
      "solver": { "end_time": 1e-5, "_y": null, "viscosity": { "_z": {} } },
      "output": { "_w": "w" }
    })";
    const SceneDesc s = parseScene(text, "<string>");
    QCOMPARE(s.materials.size(), std::size_t(1));
    QCOMPARE(s.material("steel").b, 1.5);
    const std::string json = sceneToJson(s);
    QVERIFY2(json.find("\"_") == std::string::npos, json.c_str());
    QVERIFY(difference(s, parseScene(kMinimal, "<string>", {"materials.steel.b=1.5"})).isEmpty());
    // Not a comment: "x_" is an unknown key.
    QVERIFY(parseError(kMinimal, {"chain.x_=1"}).contains("chain.x_: unknown key"));
}

void tst_SceneIO::docListsEveryKey() {
    const QString doc = readText(kSourceDir + "/docs/scene-format.md");
    QVERIFY2(!doc.isEmpty(), "cannot read docs/scene-format.md");
    for (const ObjectKeys& object : kAcceptedKeys) {
        // The parser's own list, from the message for an unknown key, must be the test's list:
        // a key added to the parser fails here until it is added to kAcceptedKeys and the doc.
        const std::string inject = object.path[0] ? std::string(object.path) + ".zz_unknown=1"
                                                  : std::string("zz_unknown=1");
        const QString message = parseError(kMinimal, {inject});
        const int at = message.indexOf("allowed keys: ");
        QVERIFY2(at >= 0, qPrintable(message));
        const QStringList parsed = message.mid(at + 14).split(", ");
        QCOMPARE(parsed, object.keys);
        for (const QString& key : object.keys) {
            // A table row whose first cell is the key: | `key` | ...
            const QRegularExpression row("^\\|\\s*`" + QRegularExpression::escape(key) + "`\\s*\\|",
                                         QRegularExpression::MultilineOption);
            QVERIFY2(doc.contains(row),
                     qPrintable("docs/scene-format.md has no table row for " + key));
        }
    }
    for (const char* topic : {"--set", "preset", "_"}) QVERIFY(doc.contains(topic));
}

void tst_SceneIO::enumNames() {
    QCOMPARE(QString(toString(ResponseLaw::Linear)), QString("linear"));
    QCOMPARE(QString(toString(ResponseLaw::ShockAdiabat)), QString("shock_adiabat"));
    QCOMPARE(QString(toString(SceneType::Chain)), QString("chain"));
}

QTEST_APPLESS_MAIN(tst_SceneIO)
#include "tst_SceneIO.moc"
