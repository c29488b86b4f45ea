// Inside OCCT translation units only. OCCT's translators report progress and
// statistics through the process-wide messenger, whose console printer writes
// to std::cout, where the command line prints its JSON. While a MutedConsole
// lives, console printers pass only failures; other printers (FreeCAD's report
// view) keep everything. Like the translators' own global settings, this is
// not safe against concurrent use.
#pragma once

#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <utility>
#include <vector>

namespace shotpaint::occt {

class MutedConsole {
 public:
  MutedConsole() {
    for (Message_SequenceOfPrinters::Iterator it(Message::DefaultMessenger()->Printers());
         it.More(); it.Next()) {
      if (it.Value()->IsKind(STANDARD_TYPE(Message_PrinterOStream))) {
        saved_.emplace_back(it.Value(), it.Value()->GetTraceLevel());
        it.Value()->SetTraceLevel(Message_Fail);
      }
    }
  }
  ~MutedConsole() {
    for (auto& [printer, level] : saved_) printer->SetTraceLevel(level);
  }
  MutedConsole(const MutedConsole&) = delete;
  MutedConsole& operator=(const MutedConsole&) = delete;

 private:
  std::vector<std::pair<Handle(Message_Printer), Message_Gravity>> saved_;
};

}  // namespace shotpaint::occt
