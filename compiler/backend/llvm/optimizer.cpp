#include "compiler/backend/llvm/optimizer.hpp"

#include <llvm/Analysis/CGSCCPassManager.h>
#include <llvm/Analysis/LoopAnalysisManager.h>
#include <llvm/IR/PassManager.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Passes/StandardInstrumentations.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/Transforms/Scalar/EarlyCSE.h>
#include <llvm/Transforms/Scalar/InstSimplifyPass.h>

#include <vector>

#include "compiler/source/diagnostic.hpp"

namespace taylorc::llvm_backend {

void verify_module(const llvm::Module& m) {
  std::string report;
  llvm::raw_string_ostream os(report);
  if (llvm::verifyModule(m, &os))
    throw CompileError("taylorc: LLVM backend: invalid IR generated for " + m.getModuleIdentifier() + ":\n" + os.str());
}

void optimise_module(llvm::Module& m, llvm::TargetMachine& tm, bool slp_vectorise, bool quick) {
  for (llvm::Function& f : m) {
    if (f.isDeclaration()) continue;
    f.addFnAttr("target-cpu", tm.getTargetCPU());
    f.addFnAttr("target-features", tm.getTargetFeatureString());
  }
  llvm::LoopAnalysisManager lam;
  llvm::FunctionAnalysisManager fam;
  llvm::CGSCCAnalysisManager cgam;
  llvm::ModuleAnalysisManager mam;
  llvm::PipelineTuningOptions tuning;
  tuning.LoopVectorization = true;
  tuning.SLPVectorization = slp_vectorise;
  // The standard instrumentations make the pipeline skip optnone functions.
  llvm::PassInstrumentationCallbacks callbacks;
  llvm::StandardInstrumentations instrumentations(m.getContext(), false);
  instrumentations.registerCallbacks(callbacks, &mam);
  llvm::PassBuilder pb(&tm, tuning, std::nullopt, &callbacks);
  pb.registerModuleAnalyses(mam);
  pb.registerCGSCCAnalyses(cgam);
  pb.registerFunctionAnalyses(fam);
  pb.registerLoopAnalyses(lam);
  pb.crossRegisterProxies(lam, fam, cgam, mam);
  std::vector<llvm::Function*> light;
  for (llvm::Function& f : m)
    if (quick && !f.isDeclaration() && f.hasFnAttribute(kQuickOptimiseAttr) &&
        f.hasFnAttribute(llvm::Attribute::NoInline))
      light.push_back(&f);
  if (!light.empty()) {
    llvm::FunctionPassManager fpm;
    fpm.addPass(llvm::EarlyCSEPass());
    fpm.addPass(llvm::InstSimplifyPass());
    for (llvm::Function* f : light) {
      fpm.run(*f, fam);
      f->addFnAttr(llvm::Attribute::OptimizeNone);  // O3 below passes them by
      // The generic scheduling model instead of the host CPU's: no post-RA
      // list scheduler (19 % of their code generation) and a cheaper
      // machine scheduler; the same instructions (target-cpu keeps the
      // features), the same jet speed on an out-of-order core
      // (docs/benchmarks.md, issue 10's third round).
      f->addFnAttr("tune-cpu", "generic");
    }
  }
  if (light.empty()) {
    llvm::ModulePassManager mpm = pb.buildPerModuleDefaultPipeline(llvm::OptimizationLevel::O3);
    mpm.run(m, mam);
  } else {
    // The module pipeline's interprocedural passes (IPSCCP, called-value
    // propagation, GlobalOpt) walk every function, optnone or not: for
    // HORUS at order 18 they took more time than the light passes. What
    // else a quick module holds (the jets' calls of their segments, initial
    // values, actions) is small: O3's function simplification suffices.
    llvm::ModulePassManager mpm;
    mpm.addPass(llvm::createModuleToFunctionPassAdaptor(
        pb.buildFunctionSimplificationPipeline(llvm::OptimizationLevel::O3, llvm::ThinOrFullLTOPhase::None)));
    mpm.run(m, mam);
  }
  // Code generation then treats them like every other function. (O3 may
  // have replaced them, e.g. dead-argument elimination: look them up again.)
  if (!light.empty())
    for (llvm::Function& f : m)
      if (f.hasFnAttribute(kQuickOptimiseAttr)) f.removeFnAttr(llvm::Attribute::OptimizeNone);
}

std::size_t count_instructions(const llvm::Module& m) {
  std::size_t n = 0;
  for (const llvm::Function& f : m) n += f.getInstructionCount();
  return n;
}

}  // namespace taylorc::llvm_backend
