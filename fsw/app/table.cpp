// The calibration table by telecommand (docs/faults.md, "The table
// telecommands"; hal/ICD.md 4.3, 5.6): TABLE_UPLOAD segments go into the
// assembler; a whole image is checked by parse_table (length, magic,
// version, CRC, hidden count, parameter count, fields, finite) and only then
// put in force (CORRECT), else refused with TableRefused and nothing
// changes. DUMP_TABLE sends the network in force down as TM_TABLE segments.
#include "fsw/app/flight_module.hpp"

namespace gpsatt::app {

namespace {

// TableRefused reasons beyond hal::TableStatus (the event table's text).
constexpr std::uint8_t kRefusedMalformed = 20;
constexpr std::uint8_t kRefusedConflict = 21;
constexpr std::uint8_t kRefusedTraining = 22;
constexpr std::uint8_t kRefusedRbf = 23;

}  // namespace

void FlightModule::refuse_table(const hal::GpsTime& t, std::uint16_t transaction,
                                std::uint8_t reason) {
  ++counters_.table.uploads_refused;
  tm_.event<hal::EventId::TableRefused>(t, transaction, reason);
}

void FlightModule::on_table_upload(const hal::TableUpload& s) {
  ++counters_.table.segments;
  const hal::AssemblyStatus a = assembler_.add(s);
  if (a == hal::AssemblyStatus::InProgress) {
    return;
  }
  if (a != hal::AssemblyStatus::Complete) {
    refuse_table(s.time, s.transaction,
                 a == hal::AssemblyStatus::Malformed ? kRefusedMalformed : kRefusedConflict);
    return;
  }
  const std::uint16_t id = assembler_.transaction();
  const hal::TableStatus st = hal::parse_table(assembler_.image(), assembler_.length(), &table_);
  assembler_.reset();
  if (st != hal::TableStatus::Ok) {
    refuse_table(s.time, id, static_cast<std::uint8_t>(st));
    return;
  }
  if (controller_.mode() == modes::Mode::Train) {
    refuse_table(s.time, id, kRefusedTraining);  // never swap a network under a training
    return;
  }
  if (controller_.params().calibrator.kind != calib::CalibratorKind::Mlp) {
    refuse_table(s.time, id, kRefusedRbf);
    return;
  }
  if (table_.hidden != params_.hidden_units) {
    params_.hidden_units = table_.hidden;
    (void)controller_.set_hidden_units(table_.hidden);  // 1..80: parse_table checked it
  }
  modes::CalibrationController::TrainedFigures fig;
  fig.loss = table_.loss;
  fig.validation_loss = table_.validation_loss;
  fig.lm_iterations = table_.lm_iterations;
  fig.outer_iterations = table_.outer_iterations;
  if (controller_.install_network(table_.hidden, table_.params.data(), table_.validation_loss) !=
          Status::Ok ||
      controller_.enter_correct(false, fig) != Status::Ok) {
    refuse_table(s.time, id, static_cast<std::uint8_t>(hal::TableStatus::NotFinite));
    return;  // not reached: parse_table checked every parameter
  }
  uploaded_ = true;
  table_samples_ = table_.samples;
  upload_accepted_ = controller_.calibrator().report().candidates_accepted;
  nv_table_dirty_ = true;  // the store writes it at the end of the next frame
  ++counters_.table.uploads_accepted;
  tm_.event<hal::EventId::TableLoaded>(s.time, id, table_.hidden, table_.validation_loss);
}

// Where the network in force came from: the last upload until a training
// swaps in another, else this calibration's mode.
hal::TableSource FlightModule::active_table_source() const {
  if (uploaded_ && controller_.calibrator().report().candidates_accepted == upload_accepted_) {
    return hal::TableSource::Ground;
  }
  return params_.calibration_mode == CalibrationMode::Known ? hal::TableSource::KnownAttitude
                                                            : hal::TableSource::UnknownAttitude;
}

// The network in force as TM_TABLE segments, all with the command's time;
// refused (CommandRefused) when no network is in force.
bool FlightModule::cmd_dump_table(const hal::Telecommand& tc) {
  if (!table_in_force()) {
    return false;
  }
  const std::size_t n = encode_active_table();
  if (n == 0) {
    return false;  // not reached: the active network has 1..80 hidden units
  }
  dump_transaction_ = static_cast<std::uint16_t>(dump_transaction_ + 1U);
  hal::TmTable seg;
  for (std::size_t i = 0; i < hal::table_segment_count(n) && i < hal::kMaxTableSegments; ++i) {
    if (hal::table_segment(table_bytes_.data(), n, dump_transaction_, i, tc.time, &seg)) {
      (void)tm_.send(seg);  // a refused write is counted by telemetry
    }
  }
  ++counters_.table.dumps;
  tm_.event<hal::EventId::TableDumped>(tc.time, dump_transaction_, n, table_.hidden);
  return true;
}

}  // namespace gpsatt::app
