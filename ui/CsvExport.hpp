// CsvExport: the run's results as CSV files, written atomically (QSaveFile: a temporary file in
// the same folder renamed into place, so a file with its final name is always whole).
//
// - The time series: a header row of the SeriesHistory's columns (SI units in the names, the
//   chain's columns are those of the CLI's history.csv) and one row per sample.
// - A field snapshot: one row per automaton, "automaton,x_m,y_m,radius_m" then every field the
//   snapshot carries, named "<field>_<unit>" (e.g. pressure_Pa, velocity_x_m_s), plus comment
//   lines (starting with '#') giving the time and step of the snapshot.
//
// These functions do not ask before replacing a file: the caller (a save dialog) has asked.
#pragma once

#include "mca/Snapshot.hpp"

#include <QString>

namespace mca::ui {

bool writeSeriesCsv(const SeriesHistory& history, const QString& path, QString* error);
bool writeFieldCsv(const Snapshot& snapshot, const QString& path, QString* error);

// The column name of a field in the field CSV: "pressure_Pa", "velocity_x_m_s", "damage".
QString fieldColumnName(Field f);

} // namespace mca::ui
