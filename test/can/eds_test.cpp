// Tests for pkm/can/eds.hpp: the CiA 306 reader on the two shipped files
// (config/eds/), default values with $NODEID, the PDO and SDO checks, every
// error class of the parser with its line, and the consistency of
// pkm-sim-drive.eds with SimulatedDrive and with what the master writes.
#include "pkm/can/eds.hpp"

#include <gtest/gtest.h>

#include <set>
#include <utility>
#include <string>
#include <vector>

#include "pkm/can/loopback.hpp"
#include "pkm/can/master.hpp"
#include "pkm/can/simulated_drive.hpp"
#include "test_data.hpp"

namespace pkm::can {
namespace {

const std::string kSimPath = pkm::test::source_path("config/eds/pkm-sim-drive.eds");
const std::string kPositionPath = pkm::test::source_path("config/eds/pkm-position-drive.eds");

const EdsFile& sim_eds() {
  static const EdsFile eds = EdsFile::load(kSimPath);
  return eds;
}
const EdsFile& position_eds() {
  static const EdsFile eds = EdsFile::load(kPositionPath);
  return eds;
}

/// The smallest valid file: [DeviceInfo], [MandatoryObjects] with 0x1000, then
/// `objects` (sections) from line kMinimalLines + 1, then [OptionalObjects] with `optional_list`.
std::string minimal_eds(const std::string& optional_list, const std::string& objects) {
  return "[DeviceInfo]\n"
         "ProductName=test\n"
         "[MandatoryObjects]\n"
         "SupportedObjects=1\n"
         "1=0x1000\n"
         "[1000]\n"
         "ParameterName=Device type\n"
         "DataType=0x0007\n"
         "AccessType=ro\n"
         "DefaultValue=0x00020192\n" +
         objects + "[OptionalObjects]\n" + optional_list;
}
constexpr int kMinimalLines = 10;  // lines of minimal_eds() before `objects`

/// parse() must throw an EdsError at `line` whose message contains `what`.
void expect_error(const std::string& text, int line, const std::string& what) {
  try {
    (void)EdsFile::parse(text, "inline.eds");
    ADD_FAILURE() << "no EdsError; expected line " << line << ": " << what;
  } catch (const EdsError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.file(), "inline.eds");
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    if (line > 0) {
      EXPECT_EQ(std::string(e.what()).rfind("inline.eds:" + std::to_string(line) + ": ", 0), 0u) << e.what();
    }
  }
}

// --- the shipped files --------------------------------------------------------

TEST(EdsFile, ParsesTheSimulatedDriveFile) {
  const EdsFile& eds = sim_eds();
  EXPECT_EQ(eds.source(), kSimPath);
  EXPECT_EQ(eds.product_name(), "pkm simulated CiA 402 drive");
  EXPECT_EQ(eds.vendor_name(), "pkmcore (fictitious vendor)");
  EXPECT_EQ(eds.vendor_number(), 0x504B4D00u);
  EXPECT_EQ(eds.product_number(), 0x53494D31u);
  EXPECT_FALSE(eds.commissioned_node_id().has_value());
  EXPECT_EQ(eds.size(), 69u);  // 80 object sections less the 11 ARRAY/RECORD heads
  EXPECT_EQ(eds.default_integer(0x1000, 0, 1), 0x00020192);
  EXPECT_EQ(eds.default_integer(0x6502, 0, 1), 0x3A0);  // csp | csv | cst | hm
  EXPECT_EQ(eds.default_integer(0x1018, 1, 1), eds.vendor_number());
}

TEST(EdsFile, ParsesThePositionDriveFile) {
  const EdsFile& eds = position_eds();
  EXPECT_EQ(eds.product_name(), "PKM-POS-1 position drive");
  EXPECT_EQ(eds.vendor_number(), 0x504B4D50u);
  EXPECT_EQ(eds.default_integer(0x6502, 0, 1), 0xA0);  // csp | hm
  EXPECT_EQ(eds.default_integer(0x1018, 2, 1), 0x504F5331);
  for (std::uint16_t absent : {0x6071, 0x6077, 0x60FF, 0x60B2}) EXPECT_FALSE(eds.has_index(absent)) << absent;
  // [0x6040] with AccessType = RWW, CRLF: the same object as [6040] in the other file, another name.
  const EdsObject* cw = eds.find(0x6040, 0);
  ASSERT_NE(cw, nullptr);
  EXPECT_EQ(cw->name, "Control word");
  EXPECT_EQ(cw->access, EdsAccess::kRww);
  EXPECT_EQ(cw->type, EdsDataType::kUnsigned16);
  const EdsObject* index = eds.find(0x60C2, 2);  // [0x60c2sub2]
  ASSERT_NE(index, nullptr);
  EXPECT_EQ(index->kind, EdsObjectKind::kRecord);
  EXPECT_EQ(eds.default_integer(0x60C2, 2, 1), -3);
}

TEST(EdsFile, FindsObjectsAndSubObjects) {
  const EdsFile& eds = sim_eds();
  const EdsObject* torque = eds.find(0x6071, 0);
  ASSERT_NE(torque, nullptr);
  EXPECT_EQ(torque->name, "Target torque");
  EXPECT_EQ(torque->type, EdsDataType::kInteger16);
  EXPECT_EQ(torque->access, EdsAccess::kRww);
  EXPECT_TRUE(torque->pdo_mappable);
  EXPECT_EQ(torque->kind, EdsObjectKind::kVar);
  EXPECT_GT(torque->line, 0);
  const EdsObject* vendor = eds.find(0x1018, 1);
  ASSERT_NE(vendor, nullptr);
  EXPECT_EQ(vendor->name, "Vendor-ID");
  EXPECT_EQ(vendor->kind, EdsObjectKind::kRecord);
  EXPECT_EQ(vendor->access, EdsAccess::kRo);
  EXPECT_EQ(eds.find(0x1018, 5), nullptr);
  EXPECT_EQ(eds.find(0x6071, 1), nullptr);
  EXPECT_EQ(eds.find(0x6073, 0), nullptr);
  EXPECT_EQ(eds.find(0x1008, 0)->type, EdsDataType::kVisibleString);
  EXPECT_EQ(bit_size(eds.find(0x1008, 0)->type), 0);
  EXPECT_EQ(to_string(eds.find(0x607A, 0)->type), "INTEGER32");
}

TEST(EdsFile, LoadNamesAMissingFile) {
  try {
    (void)EdsFile::load("/nonexistent/drive.eds");
    ADD_FAILURE() << "no EdsError";
  } catch (const EdsError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/drive.eds: cannot open", 0), 0u) << e.what();
  }
}

// --- default values -----------------------------------------------------------

TEST(EdsFile, DefaultIntegerResolvesNodeIdAndLiterals) {
  const std::string text = minimal_eds("SupportedObjects=1\n1=0x1400\n",
                                       "[1400]\nParameterName=RPDO1\nObjectType=0x9\nSubNumber=8\n"
                                       "[1400sub0]\nParameterName=n\nDataType=5\nAccessType=ro\nDefaultValue=2\n"
                                       "[1400sub1]\nParameterName=a\nDataType=7\nAccessType=rw\nDefaultValue=$NODEID+0x180\n"
                                       "[1400sub2]\nParameterName=b\nDataType=7\nAccessType=rw\nDefaultValue= 0x200 + $nodeid \n"
                                       "[1400sub3]\nParameterName=c\nDataType=4\nAccessType=rw\nDefaultValue=-12\n"
                                       "[1400sub4]\nParameterName=d\nDataType=4\nAccessType=rw\nDefaultValue=010\n"
                                       "[1400sub5]\nParameterName=e\nDataType=9\nAccessType=rw\nDefaultValue=abc\n"
                                       "[1400sub6]\nParameterName=f\nDataType=7\nAccessType=rw\n"
                                       "[1400sub7]\nParameterName=g\nDataType=8\nAccessType=rw\nDefaultValue=1.5\n");
  const EdsFile eds = EdsFile::parse(text, "inline.eds");
  EXPECT_EQ(eds.default_integer(0x1400, 0, 11), 2);
  EXPECT_EQ(eds.default_integer(0x1400, 1, 11), 0x18B);
  EXPECT_EQ(eds.default_integer(0x1400, 2, 11), 0x20B);
  EXPECT_EQ(eds.default_integer(0x1400, 1, 1), 0x181);
  EXPECT_EQ(eds.default_integer(0x1400, 3, 11), -12);
  EXPECT_EQ(eds.default_integer(0x1400, 4, 11), 8);  // CiA 306: a leading 0 is octal
  EXPECT_EQ(eds.default_integer(0x1400, 5, 11), std::nullopt);
  EXPECT_EQ(eds.default_integer(0x1400, 6, 11), std::nullopt);
  EXPECT_EQ(eds.default_integer(0x1400, 7, 11), std::nullopt);
  EXPECT_EQ(eds.default_integer(0x1401, 0, 11), std::nullopt);
  // The shipped file: the TPDO1 COB-ID, disabled (bit 31), for node 11.
  EXPECT_EQ(sim_eds().default_integer(0x1800, 1, 11), 0x8000018B);
}

TEST(EdsFile, DcfParameterValueOverridesDefaultValue) {
  const std::string text = minimal_eds("SupportedObjects=1\n1=0x1017\n",
                                       "[1017]\nParameterName=Producer heartbeat time\nDataType=0x0006\n"
                                       "AccessType=rw\nDefaultValue=0\nParameterValue=100\n"
                                       "[DeviceComissioning]\nNodeID=0x0B\nBaudrate=1000\n");
  const EdsFile dcf = EdsFile::parse(text, "inline.dcf");
  EXPECT_EQ(dcf.default_integer(0x1017, 0, 11), 100);
  EXPECT_EQ(dcf.find(0x1017, 0)->default_value, "0");
  EXPECT_EQ(dcf.commissioned_node_id(), 11);
  EXPECT_EQ(dcf.default_integer(0x1000, 0, 11), 0x00020192);  // no ParameterValue: DefaultValue
}

// --- PDO and SDO checks ---------------------------------------------------------

TEST(EdsCheck, AcceptsTheMastersCstMappingsOnTheSimulatedDrive) {
  const EdsFile& eds = sim_eds();
  EXPECT_EQ(check_pdo_entry(eds, 0x6040, 0, 16, PdoDirection::kRpdo), std::nullopt);
  EXPECT_EQ(check_pdo_entry(eds, 0x6071, 0, 16, PdoDirection::kRpdo), std::nullopt);
  EXPECT_EQ(check_pdo_entry(eds, 0x6041, 0, 16, PdoDirection::kTpdo), std::nullopt);
  EXPECT_EQ(check_pdo_entry(eds, 0x6064, 0, 32, PdoDirection::kTpdo), std::nullopt);
  EXPECT_EQ(check_pdo_entry(eds, 0x6077, 0, 16, PdoDirection::kTpdo), std::nullopt);
  EXPECT_EQ(check_pdo_entry(eds, 0x606C, 0, 32, PdoDirection::kTpdo), std::nullopt);
}

TEST(EdsCheck, RefusesTargetTorqueOnThePositionDrive) {
  const auto problem = check_pdo_entry(position_eds(), 0x6071, 0, 16, PdoDirection::kRpdo);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("0x6071:00"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("pkm-position-drive.eds"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("not in the object dictionary"), std::string::npos) << *problem;
  // The rest of the CST mapping is there on this drive too.
  EXPECT_EQ(check_pdo_entry(position_eds(), 0x6040, 0, 16, PdoDirection::kRpdo), std::nullopt);
  EXPECT_TRUE(check_pdo_entry(position_eds(), 0x6077, 0, 16, PdoDirection::kTpdo).has_value());
}

TEST(EdsCheck, RefusesAnRpdoOfAReadOnlyObject) {
  const auto problem = check_pdo_entry(sim_eds(), 0x6041, 0, 16, PdoDirection::kRpdo);
  ASSERT_TRUE(problem.has_value());
  const int line = sim_eds().find(0x6041, 0)->line;
  EXPECT_EQ(*problem, kSimPath + ":" + std::to_string(line) +
                          ": 0x6041:00 'Statusword' is ro: an RPDO (master → drive) maps only wo, rw or rww objects");
}

TEST(EdsCheck, RefusesATpdoOfAWriteOnlyObject) {
  const EdsFile eds = EdsFile::parse(
      minimal_eds("SupportedObjects=1\n1=0x2100\n",
                  "[2100]\nParameterName=Command\nDataType=0x0006\nAccessType=wo\nPDOMapping=1\n"),
      "inline.eds");
  const auto problem = check_pdo_entry(eds, 0x2100, 0, 16, PdoDirection::kTpdo);
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(*problem, "inline.eds:" + std::to_string(kMinimalLines + 1) +
                          ": 0x2100:00 'Command' is wo: a TPDO (drive → master) maps only ro, rw, rwr or const objects");
  EXPECT_EQ(check_pdo_entry(eds, 0x2100, 0, 16, PdoDirection::kRpdo), std::nullopt);
}

TEST(EdsCheck, RefusesAWrongMappingLength) {
  const auto problem = check_pdo_entry(sim_eds(), 0x6071, 0, 32, PdoDirection::kRpdo);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("0x6071:00 'Target torque' is INTEGER16 (16 bits), the mapping entry says 32 bits"),
            std::string::npos)
      << *problem;
}

TEST(EdsCheck, RefusesAnObjectThatIsNotMappable) {
  const auto problem = check_pdo_entry(sim_eds(), 0x1000, 0, 32, PdoDirection::kTpdo);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("0x1000:00 'Device type' is not PDO-mappable (PDOMapping=0)"), std::string::npos)
      << *problem;
  const auto no_sub = check_pdo_entry(sim_eds(), 0x1018, 9, 32, PdoDirection::kTpdo);
  ASSERT_TRUE(no_sub.has_value());
  EXPECT_NE(no_sub->find("0x1018 has no sub-index 9"), std::string::npos) << *no_sub;
}

TEST(EdsCheck, SdoWriteRefusesReadOnlyMissingAndWrongSize) {
  const EdsFile& eds = sim_eds();
  const auto ro = check_sdo_write(eds, 0x1000, 0, 4);
  ASSERT_TRUE(ro.has_value());
  EXPECT_NE(ro->find("0x1000:00 'Device type' is ro: it cannot be written"), std::string::npos) << *ro;
  const auto size = check_sdo_write(eds, 0x6072, 0, 4);
  ASSERT_TRUE(size.has_value());
  EXPECT_NE(size->find("0x6072:00 'Max torque' is UNSIGNED16 (2 bytes), the write has 4"), std::string::npos)
      << *size;
  EXPECT_TRUE(check_sdo_write(eds, 0x1008, 0, 4).has_value());  // const
  EXPECT_TRUE(check_sdo_write(eds, 0x6073, 0, 2).has_value());  // missing
  EXPECT_EQ(check_sdo_write(eds, 0x6072, 0, 2), std::nullopt);
  EXPECT_EQ(check_sdo_write(eds, 0x1016, 1, 4), std::nullopt);
  EXPECT_EQ(check_sdo_write(eds, 0x2000, 0, 3), std::nullopt);  // DOMAIN: any length
}

// --- parser errors, each with its line --------------------------------------------

TEST(EdsParseError, KeyOutsideASection) {
  expect_error("; a comment\n\nProductName=x\n[DeviceInfo]\n", 3, "key 'ProductName' outside any [section]");
}

TEST(EdsParseError, UnknownAccessType) {
  expect_error(minimal_eds("SupportedObjects=1\n1=0x6040\n",
                           "[6040]\nParameterName=Controlword\nDataType=0x0006\nAccessType=rx\n"),
               kMinimalLines + 4, "unknown AccessType 'rx'");
}

TEST(EdsParseError, DataTypeThatIsNotANumber) {
  expect_error(minimal_eds("SupportedObjects=1\n1=0x6040\n",
                           "[6040]\nParameterName=Controlword\nDataType=UNSIGNED16\nAccessType=rw\n"),
               kMinimalLines + 3, "DataType 'UNSIGNED16' is not a number");
  expect_error(minimal_eds("SupportedObjects=1\n1=0x6040\n",
                           "[6040]\nParameterName=Controlword\nDataType=0x0020\nAccessType=rw\n"),
               kMinimalLines + 3, "not a CiA 301 basic data type");
}

TEST(EdsParseError, ListedObjectWithoutASection) {
  // [OptionalObjects] at line 11: SupportedObjects line 12, 1=0x1000 line 13, 2=0x6041 line 14.
  expect_error(minimal_eds("SupportedObjects=2\n1=0x1000\n2=0x6041\n", ""), kMinimalLines + 4,
               "[OptionalObjects] lists 0x6041 but the file has no section for it");
  expect_error(minimal_eds("SupportedObjects=2\n1=0x1000\n", ""), kMinimalLines + 2, "entry 2= is missing");
}

TEST(EdsParseError, SubObjectWithoutItsParent) {
  expect_error(minimal_eds("SupportedObjects=0\n",
                           "\n[1018sub1]\nParameterName=Vendor-ID\nDataType=0x0007\nAccessType=ro\n"),
               kMinimalLines + 2, "sub-object section [1018sub1] has no parent object section [1018]");
}

TEST(EdsParseError, NonHexSectionThatLooksLikeAnObject) {
  expect_error(minimal_eds("SupportedObjects=0\n", "[60G0]\nParameterName=x\n"), kMinimalLines + 1,
               "section [60G0] looks like an object but is not a hex index");
  expect_error(minimal_eds("SupportedObjects=0\n", "[1018subX]\nParameterName=x\n"), kMinimalLines + 1,
               "section [1018subX] looks like an object");
  // Sections that are not objects (vendor tools, CompactSubObj names) are skipped.
  EXPECT_NO_THROW((void)EdsFile::parse(minimal_eds("SupportedObjects=0\n", "[Tools]\nA=1\n[1000Name]\nNrOfEntries=0\n"),
                                       "inline.eds"));
}

TEST(EdsParseError, MissingRequiredKeysAndSections) {
  expect_error(minimal_eds("SupportedObjects=1\n1=0x6040\n", "[6040]\nParameterName=Controlword\nAccessType=rw\n"),
               kMinimalLines + 1, "[6040] has no DataType= (required)");
  expect_error(minimal_eds("SupportedObjects=1\n1=0x1018\n", "[1018]\nParameterName=Identity\nObjectType=0x9\n"),
               kMinimalLines + 1, "[1018] has no SubNumber= (required)");
  expect_error("[MandatoryObjects]\nSupportedObjects=0\n", 0, "no [DeviceInfo] section");
  expect_error("[DeviceInfo]\n", 0, "no [MandatoryObjects] section");
}

TEST(EdsParseError, InconsistentStructure) {
  expect_error(minimal_eds("SupportedObjects=1\n1=0x1018\n",
                           "[1018]\nParameterName=Identity\nObjectType=0x9\nSubNumber=2\n"
                           "[1018sub0]\nParameterName=n\nDataType=5\nAccessType=ro\n"),
               kMinimalLines + 4, "0x1018 has SubNumber=2 but 1 [1018subN] sections");
  expect_error(minimal_eds("SupportedObjects=0\n", "[1000sub1]\nParameterName=x\nDataType=5\nAccessType=ro\n"),
               kMinimalLines + 1, "belongs to 0x1000, a VAR");
  expect_error(minimal_eds("SupportedObjects=0\n", "[0x1000]\nParameterName=again\n"), kMinimalLines + 1,
               "object 0x1000 defined twice");
  expect_error(minimal_eds("SupportedObjects=0\n", "[devicecomissioning]\n[DeviceComissioning]\n"),
               kMinimalLines + 2, "appears twice");
  expect_error(minimal_eds("SupportedObjects=0\n", "[Tools]\njust text\n"), kMinimalLines + 2,
               "is neither a [section] nor key=value");
  expect_error(minimal_eds("SupportedObjects=0\n", "[Tools]\nA=1\na=2\n"), kMinimalLines + 3,
               "key 'a' appears twice in [Tools]");
  expect_error(minimal_eds("SupportedObjects=1\n1=0x6040\n",
                           "[6040]\nParameterName=c\nDataType=6\nAccessType=rw\nPDOMapping=yes\n"),
               kMinimalLines + 5, "PDOMapping 'yes' must be 0 or 1");
}

TEST(EdsFile, AcceptsCrlfCommentsAndBlanksAroundEquals) {
  const std::string text =
      "# hash comment\r\n[DeviceInfo]\r\n  ProductName  =  spaced name  \r\n[MandatoryObjects]\r\n"
      "SupportedObjects = 1\r\n1 = 0X1000\r\n; semicolon comment\r\n[0X1000]\r\nparametername=Device type\r\n"
      "DATATYPE=0x0007\r\naccesstype=CONST\r\n";
  const EdsFile eds = EdsFile::parse(text, "inline.eds");
  EXPECT_EQ(eds.product_name(), "spaced name");
  ASSERT_NE(eds.find(0x1000, 0), nullptr);
  EXPECT_EQ(eds.find(0x1000, 0)->access, EdsAccess::kConst);
  EXPECT_EQ(eds.find(0x1000, 0)->line, 8);
}

// --- consistency with SimulatedDrive and the master ---------------------------------

/// Records the last frame a SimulatedDrive sends.
struct LastFrame final : FrameSink {
  TxStatus send(const Frame& f) noexcept override {
    frame = f;
    ++count;
    return TxStatus::kOk;
  }
  Frame frame{};
  int count{0};
};

struct ProbedObject {
  std::uint16_t index;
  std::uint8_t sub;
  std::size_t bytes;  ///< expedited size, or the segmented size of a string/domain
  bool segmented;
  bool read_only;
};

/// Every object of a SimulatedDrive, found over its SDO server: an upload of
/// each index's sub 0 (abort 0x06020000 = no such index), then of each sub,
/// and a download of the value just read (abort 0x06010002 = read only).
std::vector<ProbedObject> probe_simulated_drive() {
  LastFrame sink;
  SimulatedDrive drive(1, &sink);
  const auto request = [&](std::uint8_t cmd, std::uint16_t index, std::uint8_t sub, std::uint32_t data,
                           bool answered = true) {
    Frame f;
    f.id = SdoClient::kRequestBase + 1;
    f.len = 8;
    f.data[0] = cmd;
    put_u16(&f.data[1], index);
    f.data[3] = sub;
    put_u32(&f.data[4], data);
    const int before = sink.count;
    drive.on_frame(f, 0);
    EXPECT_EQ(sink.count, before + (answered ? 1 : 0)) << "SDO answers for " << index << ":" << int(sub);
    return sink.frame;
  };
  std::vector<ProbedObject> found;
  for (std::uint32_t index = 0x1000; index <= 0xFFFF; ++index) {
    const Frame first = request(0x40, static_cast<std::uint16_t>(index), 0, 0);
    if (first.data[0] == 0x80 && get_u32(&first.data[4]) == sdo_abort::kNoObject) continue;
    for (int sub = 0; sub <= 0xFF; ++sub) {
      const Frame up = request(0x40, static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub), 0);
      if (up.data[0] == 0x80) {
        EXPECT_EQ(get_u32(&up.data[4]), sdo_abort::kNoSubindex);
        continue;
      }
      ProbedObject p{static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub), 0, false, false};
      if (up.data[0] == 0x41) {  // segmented upload: size indicated
        p.segmented = true;
        p.bytes = get_u32(&up.data[4]);
        request(0x80, p.index, p.sub, 0, false);  // abort the transfer (no answer)
        const Frame down = request(0x21, p.index, p.sub, 1);  // segmented download of 1 byte
        p.read_only = down.data[0] == 0x80 && get_u32(&down.data[4]) == sdo_abort::kReadOnly;
        if (!p.read_only) request(0x80, p.index, p.sub, 0, false);
      } else {
        p.bytes = 4 - ((up.data[0] >> 2) & 3);
        const std::uint8_t cmd = static_cast<std::uint8_t>(0x23 | ((4 - p.bytes) << 2));
        const Frame down = request(cmd, p.index, p.sub, get_u32(&up.data[4]));
        p.read_only = down.data[0] == 0x80 && get_u32(&down.data[4]) == sdo_abort::kReadOnly;
      }
      found.push_back(p);
    }
  }
  return found;
}

TEST(EdsConsistency, EveryObjectOfTheSimulatedDriveIsInTheSimDriveFile) {
  const EdsFile& eds = sim_eds();
  const std::vector<ProbedObject> objects = probe_simulated_drive();
  ASSERT_EQ(objects.size(), 67u);  // the probe found the whole dictionary (65 entries + 0x1008 + 0x2000)
  for (const ProbedObject& p : objects) {
    SCOPED_TRACE(::testing::Message() << std::hex << "0x" << p.index << ":" << int(p.sub));
    const EdsObject* o = eds.find(p.index, p.sub);
    ASSERT_NE(o, nullptr) << "SimulatedDrive has it, " << kSimPath << " does not";
    const int bits = bit_size(o->type);
    if (p.segmented) {
      EXPECT_EQ(bits, 0) << "a string or domain in the drive, " << to_string(o->type) << " in the file";
    } else {
      EXPECT_EQ(static_cast<std::size_t>(bits), 8 * p.bytes) << to_string(o->type);
    }
    const bool eds_read_only = o->access == EdsAccess::kRo || o->access == EdsAccess::kConst;
    EXPECT_EQ(p.read_only, eds_read_only) << "file says " << to_string(o->access);
  }
}

TEST(EdsConsistency, DefaultsOfTheSimDriveFileAreTheSimulatedDrivesValues) {
  const EdsFile& eds = sim_eds();
  LastFrame sink;
  const std::uint8_t node = 11;
  const SimulatedDrive drive(node, &sink);
  // 0x6041: the drive's live statusword (0x0200 before start()).
  const std::set<std::uint16_t> differ{0x6041};
  std::set<std::pair<std::uint16_t, std::uint8_t>> present;
  for (const ProbedObject& p : probe_simulated_drive()) present.insert({p.index, p.sub});
  int compared = 0;
  for (const EdsObject& o : eds.objects()) {
    if (differ.count(o.index) != 0 || bit_size(o.type) == 0 || bit_size(o.type) > 32) continue;
    const auto def = eds.default_integer(o.index, o.sub, node);
    ASSERT_TRUE(def.has_value()) << o.index << ":" << int(o.sub);
    if (present.count({o.index, o.sub}) == 0) continue;  // not in the simulation (0x1018, 0x6080 …)
    const std::uint32_t mask = bit_size(o.type) == 32 ? 0xFFFFFFFFu : (1u << bit_size(o.type)) - 1u;
    EXPECT_EQ(drive.value(o.index, o.sub), static_cast<std::uint32_t>(*def) & mask)
        << std::hex << "0x" << o.index << ":" << int(o.sub) << " '" << o.name << "'";
    ++compared;
  }
  EXPECT_EQ(compared, 64);  // the 65 expedited entries less 0x6041
  EXPECT_EQ(eds.default_integer(0x6502, 0, node), 0x3A0);
  EXPECT_EQ(drive.value(0x6502, 0), 0x3A0u);  // csp csv cst hm, as the file says
}

TEST(EdsConsistency, ObjectsInTheFileThatTheSimulatedDriveLacks) {
  // The file describes the whole csp/csv/cst/homing drive; SimulatedDrive
  // plays all of it but the velocity and torque offsets (docs/canopen.md, EDS/DCF import).
  std::set<std::uint16_t> probed;
  for (const ProbedObject& p : probe_simulated_drive()) probed.insert(p.index);
  std::set<std::uint16_t> lacking;
  for (const EdsObject& o : sim_eds().objects())
    if (probed.count(o.index) == 0) lacking.insert(o.index);
  const std::set<std::uint16_t> expected{0x60B1, 0x60B2};
  EXPECT_EQ(lacking, expected);
}

/// An SDO download the master sent at start-up.
struct StartupWrite {
  std::uint16_t index;
  std::uint8_t sub;
  std::uint8_t bytes;
  std::uint32_t value;
};

/// Runs the master's start-up against one SimulatedDrive (node 1, velocity
/// TPDO on) on the loopback bus and records every expedited SDO download it sends.
std::vector<StartupWrite> master_startup_writes() {
  LoopbackBus<3> bus;  // 0: master, 1: drive, 2: monitor
  MasterConfig config;
  config.drive_count = 1;
  config.drives[0].velocity_tpdo = true;
  EXPECT_TRUE(validate(config).ok) << validate(config).message;
  CanopenMaster master(config, bus.endpoint(0));
  SimulatedDrive drive(1, &bus.endpoint(1));
  drive.start(0);
  Frame f;
  while (bus.endpoint(0).receive(f, nullptr)) {}
  while (bus.endpoint(2).receive(f, nullptr)) {}
  master.start(0);
  std::vector<StartupWrite> writes;
  TimeUs now = 0;
  for (int k = 0; k < 2000 && master.phase() != MasterPhase::kRunning; ++k) {
    now += 1000;
    while (bus.endpoint(0).receive(f, nullptr)) master.on_frame(f, now);
    master.update(now);
    master.transmit(now);
    while (bus.endpoint(1).receive(f, nullptr)) drive.on_frame(f, now);
    drive.poll(now);
    while (bus.endpoint(2).receive(f, nullptr)) {
      const bool expedited_download = (f.data[0] & 0xE3) == 0x23;
      if (f.id == SdoClient::kRequestBase + 1 && f.len == 8 && expedited_download)
        writes.push_back({get_u16(&f.data[1]), f.data[3], static_cast<std::uint8_t>(4 - ((f.data[0] >> 2) & 3)),
                          get_u32(&f.data[4])});
    }
  }
  EXPECT_EQ(master.phase(), MasterPhase::kRunning);
  return writes;
}

TEST(EdsConsistency, WhatTheMasterWritesAndMapsPassesTheSimDriveFile) {
  const std::vector<StartupWrite> writes = master_startup_writes();
  ASSERT_GE(writes.size(), 25u);
  int mappings = 0;
  for (const StartupWrite& w : writes) {
    SCOPED_TRACE(::testing::Message() << std::hex << "0x" << w.index << ":" << int(w.sub));
    EXPECT_EQ(check_sdo_write(sim_eds(), w.index, w.sub, w.bytes), std::nullopt);
    const bool rpdo_map = w.index >= 0x1600 && w.index <= 0x17FF;
    const bool tpdo_map = w.index >= 0x1A00 && w.index <= 0x1BFF;
    if ((rpdo_map || tpdo_map) && w.sub >= 1) {
      EXPECT_EQ(check_pdo_entry(sim_eds(), static_cast<std::uint16_t>(w.value >> 16),
                                static_cast<std::uint8_t>(w.value >> 8), static_cast<std::uint8_t>(w.value),
                                rpdo_map ? PdoDirection::kRpdo : PdoDirection::kTpdo),
                std::nullopt);
      ++mappings;
    }
  }
  EXPECT_EQ(mappings, 6);  // RPDO1 {6040, 6071}, TPDO1 {6041, 6064, 6077}, TPDO2 {606C}
}

TEST(EdsConsistency, TheMastersCstStartUpIsRefusedByThePositionDriveFile) {
  std::set<std::uint16_t> refused;
  for (const StartupWrite& w : master_startup_writes()) {
    const bool rpdo_map = w.index >= 0x1600 && w.index <= 0x17FF;
    const bool tpdo_map = w.index >= 0x1A00 && w.index <= 0x1BFF;
    if ((rpdo_map || tpdo_map) && w.sub >= 1 &&
        check_pdo_entry(position_eds(), static_cast<std::uint16_t>(w.value >> 16),
                        static_cast<std::uint8_t>(w.value >> 8), static_cast<std::uint8_t>(w.value),
                        rpdo_map ? PdoDirection::kRpdo : PdoDirection::kTpdo))
      refused.insert(static_cast<std::uint16_t>(w.value >> 16));
    if (w.index == 0x60C2 || w.index == 0x1017 || w.index == 0x6072) {
      EXPECT_EQ(check_sdo_write(position_eds(), w.index, w.sub, w.bytes), std::nullopt);
    }
  }
  EXPECT_EQ(refused, (std::set<std::uint16_t>{0x6071, 0x6077}));
}

}  // namespace
}  // namespace pkm::can
