using System;
using Mono.Cecil;
using Mono.Cecil.Cil;

// Debian's Mono 6.8 declares ReadOnlySpan<T>'s `ref readonly` members (the indexer,
// GetPinnableReference) as plain `ref T`, without the `modreq(InAttribute)` on the return type that
// netstandard 2.1 declares (and every compiler emits at a call site), so any netstandard2.1
// assembly that indexes or pins a ReadOnlySpan fails there with MissingMethodException (Unity's own
// Mono build declares them as netstandard does). This rewrites those call sites of one assembly to
// Mono's signature and changes nothing else, so the benchmark runs the IL Unity compiles.
// Usage: MonoShim <in.dll> <out.dll>
static class MonoShim
{
    static int Main(string[] args)
    {
        if (args.Length != 2) { Console.Error.WriteLine("usage: MonoShim <in.dll> <out.dll>"); return 2; }
        int patched = 0;
        using (var asm = AssemblyDefinition.ReadAssembly(args[0]))
        {
            foreach (TypeDefinition type in asm.MainModule.GetTypes())
                foreach (MethodDefinition method in type.Methods)
                {
                    if (!method.HasBody) continue;
                    foreach (Instruction ins in method.Body.Instructions)
                    {
                        if (!(ins.Operand is MethodReference m) || m.DeclaringType.Name != "ReadOnlySpan`1") continue;
                        if (!(m.ReturnType is RequiredModifierType mod)) continue;
                        var plain = new MethodReference(m.Name, mod.ElementType, m.DeclaringType) { HasThis = m.HasThis };
                        foreach (ParameterDefinition p in m.Parameters) plain.Parameters.Add(new ParameterDefinition(p.ParameterType));
                        ins.Operand = plain;
                        patched++;
                    }
                }
            asm.Write(args[1]);
        }
        Console.WriteLine("MonoShim: " + patched + " ReadOnlySpan<T> call(s) rewritten in " + args[1]);
        return 0;
    }
}
